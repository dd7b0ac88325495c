# @package _global_
# MoveToBeacon: DQN from demonstrations (DQfD) on the 20 x 20 grid, 26.21 (worst seed 26.19) on 3 seeds, 100
# test episodes; SC2LE FullyConv 26. 64 batched worlds, 292k env steps, about 3 min on 2 cores.
# MoveToBeaconExpert plays the first 320 episodes (5 per world), kept in the replay and imitated through
# DQfD's large-margin loss (agent.policy.margin); FullyConv [8, 16] over the own units and the beacon.
#   python train.py experiment=move2beacon
defaults:
  - override /env: move2beacon
  - override /network: fully_conv
  - override /action_space: grid20
  - override /reward: sparse
  - override /replay: frames
  - override /agent: grid
  - _self_
env:
  observation:
    _target_: sc2hrl.envs.objectives.ObjectiveChannels
    height: 20
    width: 20
    objective: beacon
    hp_levels: 0
    army_reach: 0
  num_envs: 64
  batched: true
agent:
  batch_size: 64
  learning_starts: 5000
  train_frequency: 32
  target_update_period: 4000
  target_update_unit: steps
  supervised_episodes: 320
  policy:
    gamma: 0.9
    margin: 0.8
network:
  channels: [8, 16]
optim:
  lr: 0.001
replay:
  capacity: 300000
schedule:
  decay: 60000.0
train:
  episodes: 1000000
  max_steps: 300000
  model_save_period: 640
eval:
  every_episodes: 640
  episodes: 20
  num_envs: 10
num_threads: 2
