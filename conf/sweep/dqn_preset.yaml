# @package _global_
# The DQN's search space around a preset that fixes its own env, network, replay and budget (an
# image-based DQN such as experiment=hdrln_flat_grid): learning rate, epsilon decay, target period,
# batch, update frequency, n-step returns and double DQN. Optuna TPE with median pruning on the
# periodic greedy evaluations (validation episodes: seeds seed + 10000 on; a held-out test uses
# evaluate.py's own seed range). Unlike sweep=dqn it sets no budget, network or replay of its own.
#   python train.py -m +sweep=dqn_preset experiment=hdrln_flat_grid hydra.sweeper.n_trials=10
# The objective is the last periodic evaluation's mean return. Re-running the same command resumes
# the study. Results: multirun/sweeps/dqn_preset-<env>/ (trials.csv, plots, optuna.db).
defaults:
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe
  - override /hydra/sweeper/pruner: median

train:
  progress: false
eval:
  every_episodes: 320      # each evaluation is reported to the pruner (step = episodes)
  episodes: 20

hydra:
  sweep:
    dir: multirun/sweeps/dqn_preset-${hydra.runtime.choices.env}
  sweeper:
    study_name: dqn_preset-${hydra.runtime.choices.env}
    direction: maximize
    n_trials: 10
    n_jobs: 1
    sampler:
      seed: 0
      n_startup_trials: 5
    pruner:
      n_startup_trials: 3
      n_warmup_steps: 640  # episodes before a trial can be pruned (epsilon still high before)
    params:
      optim.lr: tag(log, interval(1e-4, 3e-3))
      schedule.decay: tag(log, interval(20000, 150000))
      agent.target_update_period: tag(log, int(interval(500, 8000)))
      agent.batch_size: choice(32, 64, 128)
      agent.train_frequency: choice(8, 16, 32)
      agent.n_step: choice(1, 3)
      agent.policy.double_dqn: choice(true, false)
