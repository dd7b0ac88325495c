# @package _global_
# Acrobot, the report's toy (3 torques, 1500-step limit): DQN, -80.7 on 1000 test episodes (none at the limit).
#   python train.py experiment=acrobot
defaults:
  - override /env: acrobot
  - _self_
agent:
  batch_size: 64
  target_update_period: 500
  target_update_unit: steps
optim:
  lr: 0.0005
schedule:
  start: 1.0
  decay: 10000.0
train:
  episodes: 1000
  max_steps: 80000
eval:
  every_episodes: 20
  episodes: 20
