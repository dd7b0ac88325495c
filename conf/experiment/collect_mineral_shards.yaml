# @package _global_
# CollectMineralShards: per-unit DQfD, 102.13 (worst seed 98.64) on 3 seeds, 100 test episodes; SC2LE
# FullyConv 103. 64 batched worlds, 500k env steps, about 15 min on 2 cores.
# Each step commands one marine, the two in turn (action_space.per_unit; the façade reads them from
# feature_units), seen through env.channels=[turn_distance] (every cell's closeness to the marine in turn
# and to the other); the expert sends the marine in turn to the nearest shard the other is not nearer to
# (env.target=unclaimed_neutral) for the first 640 episodes, kept in the replay; 10-step returns; best.pt
# chosen on 100 evaluation episodes.
#   python train.py experiment=collect_mineral_shards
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
    hp_levels: 0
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
