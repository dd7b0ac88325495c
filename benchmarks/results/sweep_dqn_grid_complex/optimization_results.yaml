name: optuna
study_name: dqn_preset-complex_domain
storage: sqlite:///multirun/sweeps/dqn_preset-complex_domain/optuna.db
direction: maximize
n_trials:
  COMPLETE: 6
  PRUNED: 4
best_trial: 1
best_value: 26.85
best_params:
  optim.lr: 0.002329262676497441
  schedule.decay: 23077.61365470946
  agent.target_update_period: 636
  agent.batch_size: 64
  agent.train_frequency: 16
  agent.n_step: 3
  agent.policy.double_dqn: false
