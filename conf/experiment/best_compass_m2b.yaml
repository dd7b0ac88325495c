# @package _global_
# A compass agent that learns MoveToBeacon in about 90 s on 2 CPU cores (docs/minigames.md,
# "Learning check"): one-hot unit channels at 16 x 16 (a linear layer can then read "beacon x
# minus marine x"; the single player_relative layer cannot), an MLP, a stronger `diff` shaping
# (weight 20: the normalised term is at most 0.042 per step otherwise), gamma 0.5 (the shaped
# reward is almost immediate) and a fast epsilon decay.
#   python train.py experiment=best_compass_m2b
defaults:
  - override /env: move2beacon
  - override /agent: compass
  - override /network: mlp
env:
  observation:
    _target_: sc2hrl.envs.observations.UnitChannels
    height: 16
    width: 16
reward:
  weight: 20.0
network:
  hidden: [256, 256]
agent:
  gamma: 0.5
  batch_size: 64
  eps_start: 0.95
  eps_end: 0.05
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
