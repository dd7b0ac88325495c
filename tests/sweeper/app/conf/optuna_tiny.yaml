# the app with a fast search space; used as --config-name=optuna_tiny
defaults:
  - config
  - override hydra/sweeper: optuna
  - _self_

hydra:
  sweeper:
    n_trials: 4
    plots: false
    tensorboard: false
    sampler:
      seed: 0
    params:
      x: interval(0, 1)
      y: tag(log, interval(0.1, 10))
