name: optuna
study_name: lr_eps_decay-cartpole-dqn
storage: sqlite:///<sweep dir>/optuna.db
direction: maximize
n_trials:
  COMPLETE: 6
  PRUNED: 4
best_trial: 3
best_value: 192.3
best_params:
  optim.lr: 0.00020547625125911338
  agent.eps_decay: 121499.92146851389
