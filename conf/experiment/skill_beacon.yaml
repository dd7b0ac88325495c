# @package _global_
# The hierarchy's beacon skill: experiment=move2beacon seeing the skills' shared observation (own units,
# objective, its hit points in 16 levels), 26.21 (worst 26.19) on 3 seeds of its minigame.
#   python train.py experiment=skill_beacon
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
    hp_levels: 16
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
