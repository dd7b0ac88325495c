# @package _global_
# The 2019 report's grid agent on CollectMineralShards, its appendix Table 4: a 20 x 20 Move_screen
# grid, batch 128, lr 1e-4, eps 1 -> 0.1 decay 1e6, save period 500, replay 1.5e6; the report's
# network (network=report_conv) on the one unit layer 64 x 64, the `distance` reward of the grid
# agent. The learning rule: experiment=report/dqn. It reached ~8 shards per episode, below random (17).
# Where Table 4 is silent: gamma 0.99 and target period 5 episodes (Tables 1 and 5), 30000
# episodes and a test of 50 episodes every 3000 (the grid agent's MoveToBeacon budget, Table 3).
# The uint8 frame replay of 1.5e6 screens preallocates about 5.9 GiB.
#   python train.py experiment=report/grid_cms
defaults:
  - /experiment/report/dqn
  - override /env: collect_mineral_shards
  - override /agent: dqn             # not agent=grid: its FullyConv grid keys would reach report_conv
  - override /action_space: grid20
  - override /reward: distance        # the report's grid-agent reward
  - override /network: report_conv
  - override /replay: frames
  - _self_
env:
  observation:
    height: 64
    width: 64
agent:
  learning_starts: 1000
  batch_size: 128
  target_update_period: 5
  policy:
    gamma: 0.99
schedule:
  start: 1.0
  end: 0.1
  decay: 1000000
replay:
  capacity: 1500000
  obs_dtype: uint8
optim:
  lr: 1.0e-4
train:
  episodes: 30000
  model_save_period: 500
eval:
  every_episodes: 3000
  episodes: 50
