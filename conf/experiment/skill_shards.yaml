# @package _global_
# The hierarchy's shards skill: experiment=collect_mineral_shards (per-unit) seeing the skills' shared
# observation, 102.98 (worst 102.14) on 3 seeds of its minigame; in the complex domain it commands the
# marine in turn (action_space.unit_commands=true).
#   python train.py experiment=skill_shards
defaults:
  - override /env: collect_mineral_shards
  - override /network: fully_conv
  - override /action_space: grid20
  - override /reward: sparse
  - override /replay: frames
  - override /agent: grid
  - _self_
env:
  use_feature_units: true
  observation:
    _target_: sc2hrl.envs.objectives.ObjectiveChannels
    height: 20
    width: 20
    objective: shards
    hp_levels: 16
    army_reach: 0
  target: unclaimed_neutral
  channels: [turn_distance]
  num_envs: 64
  batched: true
agent:
  batch_size: 64
  learning_starts: 5000
  train_frequency: 32
  target_update_period: 4000
  target_update_unit: steps
  supervised_episodes: 640
  n_step: 10
  policy:
    gamma: 0.9
    margin: 0.8
network:
  channels: [8, 16]
optim:
  lr: 0.001
action_space:
  per_unit: true
replay:
  capacity: 500000
schedule:
  decay: 60000.0
train:
  episodes: 1000000
  max_steps: 500000
  model_save_period: 640
eval:
  every_episodes: 640
  episodes: 100
  num_envs: 10
num_threads: 2
