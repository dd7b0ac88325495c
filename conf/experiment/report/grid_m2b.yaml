# @package _global_
# The 2019 report's grid agent on MoveToBeacon, its appendix Table 3 (FACTS section 1): Move_screen
# to one of 84 x 64 cells, the `distance` reward, batch 32, lr 1e-4, eps 0.95 -> 0.05 decay 80000,
# replay 1.5e6, 30000 episodes, 50 test episodes every 3000, save period 50, step_mul 32 (its spec
# summary: 60 agent steps per episode); the report's network (network=report_conv) on the one
# unit layer, 84 x 64. The learning rule: experiment=report/dqn. It reached ~8 beacons on average.
# Its spec summary also lists supervised episodes (a scripted expert fills the replay first); their
# number is not in the sources this project holds (the report's Table 3 as quoted to us), so
# agent.supervised_episodes stays 0 here: set it to the report's value where known.
# Where Table 3 is silent: gamma 0.99, target period 5 episodes (Tables 1 and 5). The uint8
# frame replay of 1.5e6 screens preallocates about 7.7 GiB; lower replay.capacity on a small machine.
#   python train.py experiment=report/grid_m2b
defaults:
  - /experiment/report/dqn
  - override /env: move2beacon
  - override /agent: dqn             # not agent=grid: its FullyConv grid keys would reach report_conv
  - override /action_space: grid
  - override /reward: distance        # the report's grid-agent reward
  - override /network: report_conv
  - override /replay: frames
  - _self_
env:
  step_mul: 32
  observation:
    height: 64
    width: 84
agent:
  learning_starts: 1000
  batch_size: 32
  target_update_period: 5
  supervised_episodes: 0
  policy:
    gamma: 0.99
schedule:
  start: 0.95
  end: 0.05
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
