# @package _global_
# The report's open question: which Adam learning rate x epsilon decay works? Optuna TPE over
# optim.lr x schedule.decay (both log scale), median pruning on the periodic evaluations.
#
#   python train.py -m +sweep=lr_eps_decay                       # CartPole (env=cartpole default)
#   python train.py -m +sweep=lr_eps_decay env=acrobot           # any toy problem
#   python train.py -m +sweep=lr_eps_decay hydra.sweeper.n_trials=50 hydra/launcher=joblib \
#       hydra.sweeper.n_jobs=4 hydra.launcher.n_jobs=4           # 4 trials at once
#
# Re-running the same command resumes the study (storage and sweep dir are stable per env+agent)
# and runs only the missing trials. Results: multirun/sweeps/lr_eps_decay-<env>-<agent>/.
defaults:
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe
  - override /hydra/sweeper/pruner: median

train:
  episodes: 500            # per trial; the report needed ~1500 on CartPole for 1500/1500
eval:
  every_episodes: 50       # each evaluation is reported to the pruner (step = episodes)
  episodes: 10

hydra:
  sweep:
    dir: multirun/sweeps/lr_eps_decay-${hydra.runtime.choices.env}-${hydra.runtime.choices.agent}
  sweeper:
    study_name: lr_eps_decay-${hydra.runtime.choices.env}-${hydra.runtime.choices.agent}
    direction: maximize    # the mean evaluation return
    n_trials: 24
    n_jobs: 1
    sampler:
      seed: 0
      n_startup_trials: 8  # random trials before TPE models the good region
    pruner:
      n_startup_trials: 4  # finished trials before anything is pruned
      n_warmup_steps: 150  # episodes before a trial can be pruned (learning_starts, epsilon)
    params:
      optim.lr: tag(log, interval(1e-5, 1e-2))
      schedule.decay: tag(log, interval(2000, 200000))
