# @package _global_
# The 2019 report's grid agent on DefeatRoaches, its appendix Table 5 (there mislabelled
# "CollectMineralShards"): gamma 0.99, batch 32, lr 1e-4, eps 1 -> 0.1 decay 80000, target period
# 5 episodes, save period 50, replay 1.5e6; Attack_screen to one of 20 x 20 cells, the report's
# network (network=report_conv) on the one unit layer 64 x 64. The learning rule:
# experiment=report/dqn. It reached ~30 per episode on average (max 250).
# Where Table 5 is silent: the game's own (sparse) reward, since a distance to "the" roach means
# little once the fight starts; 30000 episodes and a test of 50 episodes every 3000 (Table 3's
# budget). The uint8 frame replay of 1.5e6 screens preallocates about 5.9 GiB.
#   python train.py experiment=report/grid_dr
defaults:
  - /experiment/report/dqn
  - override /env: defeat_roaches
  - override /agent: dqn             # not agent=grid: its FullyConv grid keys would reach report_conv
  - override /action_space: grid20
  - override /reward: sparse
  - override /network: report_conv
  - override /replay: frames
  - _self_
env:
  observation:
    height: 64
    width: 64
action_space:
  function: Attack_screen
agent:
  learning_starts: 1000
  batch_size: 32
  target_update_period: 5
  policy:
    gamma: 0.99
schedule:
  start: 1.0
  end: 0.1
  decay: 80000
replay:
  capacity: 1500000
  obs_dtype: uint8
optim:
  lr: 1.0e-4
train:
  episodes: 30000
  model_save_period: 50
eval:
  every_episodes: 3000
  episodes: 50
