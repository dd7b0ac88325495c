# @package _global_
# The 2019 report's compass agent on MoveToBeacon (its appendix): batch 32, lr 2e-4,
# eps 0.95 -> 0.05 over 80000 steps, replay 1e6, 2000 episodes, a test every 200 episodes;
# `diff` reward. It reached ~21-22 beacons at best. The 1e6-screen uint8 replay preallocates
# 2 x 1e6 x 64 x 64 bytes = 8.2 GB; lower replay.capacity on a small machine.
#   python train.py experiment=report_compass_m2b
defaults:
  - override /env: move2beacon
  - override /agent: report_compass   # the report's preset (agent=compass is our learning one)
agent:
  batch_size: 32
schedule:
  start: 0.95
  end: 0.05
  decay: 80000
replay:
  capacity: 1000000
optim:
  lr: 2.0e-4
train:
  episodes: 2000
  model_save_period: 50
eval:
  every_episodes: 200
  episodes: 50
