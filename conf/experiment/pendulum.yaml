# @package _global_
# Pendulum swing-up, the report's toy with 5 torque levels (its own suggestion): DQN, 1471.6 of 1500 on 1000
# test episodes, no zero-reward episode (the straight-down start included). About 5 min on 2 cores.
#   python train.py experiment=pendulum
defaults:
  - override /env: pendulum5
  - _self_
agent:
  batch_size: 64
  target_update_period: 500
  target_update_unit: steps
  supervised_episodes: 4
optim:
  lr: 0.0005
replay:
  capacity: 200000
schedule:
  start: 1.0
  decay: 20000.0
train:
  episodes: 1000
  max_steps: 90000
  model_save_period: 10
eval:
  every_episodes: 4
  episodes: 8
