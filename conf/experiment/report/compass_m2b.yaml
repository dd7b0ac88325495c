# @package _global_
# The 2019 report's compass agent on MoveToBeacon, its appendix Table 2 (FACTS section 1): batch
# 32, lr 2e-4, eps 0.95 -> 0.05 decay 80000, replay 1e6, 2000 episodes, 50 test episodes every 200;
# 4 compass moves, the `diff` reward at the report's scale (about +1 per step straight at the
# beacon: reward.normaliser 3.0 pixels, what a marine walks per agent step at step_mul 8), the one
# 2-D unit layer 64 x 64, the report's one network for all minigames (network=report_conv: 3 conv
# + 3 FC). The learning rule: experiment=report/dqn. It reached ~21-22 beacons at best.
# Where Table 2 is silent: gamma 0.99, target period 5 episodes and save period 50 (Table 1's and
# Table 5's values). The uint8 frame replay of 1e6 screens preallocates about 3.9 GiB; lower
# replay.capacity on a small machine.
#   python train.py experiment=report/compass_m2b
defaults:
  - /experiment/report/dqn
  - override /env: move2beacon
  - override /agent: report_compass
  - override /network: report_conv
  - _self_
reward:
  normaliser: 3.0
agent:
  batch_size: 32
  target_update_period: 5
  policy:
    gamma: 0.99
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
