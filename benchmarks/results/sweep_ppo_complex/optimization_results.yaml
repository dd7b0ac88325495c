name: optuna
study_name: ppo-complex_domain
storage: sqlite:///multirun/sweeps/ppo-complex_domain/optuna.db
direction: maximize
n_trials:
  COMPLETE: 7
  PRUNED: 5
best_trial: 8
best_value: 15.8
best_params:
  optim.lr: 0.002245793693308044
  agent.entropy_coef: 0.00022415019992766134
  agent.clip: 0.22249517013206804
  agent.gae_lambda: 0.8518455250532434
