# @package _global_
# Acrobot, the report's toy (3 torques, 1500-step limit): DQN with the best of a 12-trial Optuna study
# (conf/sweep/dqn.yaml at 250k env steps, chosen on validation episodes; results in
# benchmarks/results/sweep_dqn_acrobot/).
#   python train.py experiment=acrobot
defaults:
  - override /env: acrobot
  - _self_
agent:
  batch_size: 128
  n_step: 1
  learning_starts: 1000
  target_update_period: 406
  target_update_unit: steps
  policy:
    double_dqn: true
    gamma: 0.99
optim:
  lr: 0.0017794546997049725
schedule:
  start: 1.0
  end: 0.01
  decay: 17545.934855538642
replay:
  capacity: 100000
network:
  hidden: [128, 128]
train:
  episodes: 5000
  max_steps: 250000
  model_save_period: 50
eval:
  every_episodes: 100
  episodes: 50
