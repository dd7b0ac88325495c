name: optuna
study_name: dqn-acrobot-250k
storage: sqlite:///multirun/sweeps/dqn-acrobot-250k/optuna.db
direction: maximize
n_trials:
  COMPLETE: 6
  PRUNED: 6
best_trial: 4
best_value: -62.66
best_params:
  agent.n_step: 1
  agent.policy.double_dqn: true
  optim.lr: 0.0017794546997049725
  schedule.decay: 17545.934855538642
  agent.target_update_period: 406
  agent.batch_size: 128
  agent.policy.gamma: 0.99
