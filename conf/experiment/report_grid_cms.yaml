# @package _global_
# The report's grid agent on CollectMineralShards: a 20 x 20 grid, batch 128, lr 1e-4,
# eps 1 -> 0.1 over 1e6 steps, models saved every 500 episodes. It reached ~8 shards per episode,
# below random (17). Episode count and replay are not in the report: 30000 and 1e6 here
# (the replay, one frame per transition, preallocates about 1.02 x 1e6 x 64 x 84 bytes = 5.1 GiB).
defaults:
  - override /env: collect_mineral_shards
  - override /agent: grid
  - override /action_space: grid20
agent:
  batch_size: 128
schedule:
  start: 1.0
  end: 0.1
  decay: 1000000
replay:
  capacity: 1000000
optim:
  lr: 1.0e-4
train:
  episodes: 30000
  model_save_period: 500
eval:
  every_episodes: 3000
  episodes: 50
