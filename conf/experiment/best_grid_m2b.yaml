# @package _global_
# A grid agent that learns MoveToBeacon in 30 episodes (docs/minigames.md, "Learning check":
# 18.95 beacons in 20 greedy test episodes; random clicks 0.1): FullyConv on a 20 x 20 single
# layer with one Q value per cell of a 20 x 20 grid, the game's sparse reward, fast epsilon decay.
#   python train.py experiment=best_grid_m2b
defaults:
  - override /env: move2beacon
  - override /agent: grid
  - override /action_space: grid20
  - override /reward: sparse
env:
  observation:
    height: 20
    width: 20
agent:
  gamma: 0.9
  batch_size: 64
  eps_decay: 2000
  learning_starts: 500
  train_frequency: 2
  target_update_period: 250
  target_update_unit: steps
  replay_capacity: 20000
optim:
  lr: 1.0e-3
train:
  episodes: 30
  model_save_period: 10
eval:
  every_episodes: 30
  episodes: 20
  num_envs: 4
