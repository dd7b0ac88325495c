name: optuna
study_name: dqn-acrobot
storage: sqlite:///multirun/sweeps/dqn-acrobot/optuna.db
direction: maximize
n_trials:
  COMPLETE: 16
  PRUNED: 14
best_trial: 1
best_value: -74.23333333333333
best_params:
  optim.lr: 0.002329262676497441
  schedule.decay: 2474.286799533495
  agent.target_update_period: 129
  agent.batch_size: 64
  agent.policy.gamma: 0.99
  agent.n_step: 3
  agent.policy.double_dqn: false
