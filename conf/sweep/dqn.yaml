# @package _global_
# The DQN's search space on a toy problem: learning rate, epsilon decay, target period, batch, discount,
# n-step returns and double DQN, Optuna TPE with median pruning on the periodic greedy evaluations
# (validation episodes: seeds seed + 10000 on; a held-out test uses evaluate.py's own seed range).
#   python train.py -m +sweep=dqn env=acrobot                    # 30 trials of 100k env steps
#   python train.py -m +sweep=dqn env=cartpole hydra.sweeper.n_trials=10
# The objective is the last periodic evaluation's mean return (30 greedy episodes). Re-running the
# same command resumes the study. Results: multirun/sweeps/dqn-<env>/ (trials.csv, plots/, optuna.db).
defaults:
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe
  - override /hydra/sweeper/pruner: median

agent:
  learning_starts: 1000
  target_update_unit: steps
schedule:
  start: 1.0
  end: 0.01
replay:
  capacity: 100000
network:
  hidden: [128, 128]
train:
  episodes: 5000
  max_steps: 100000        # per trial: the budget, whatever the episode lengths
  model_save_period: 50
  progress: false
eval:
  every_episodes: 50       # each evaluation is reported to the pruner (step = episodes)
  episodes: 30

hydra:
  sweep:
    dir: multirun/sweeps/dqn-${hydra.runtime.choices.env}
  sweeper:
    study_name: dqn-${hydra.runtime.choices.env}
    direction: maximize
    n_trials: 30
    n_jobs: 1
    sampler:
      seed: 0
      n_startup_trials: 10
    pruner:
      n_startup_trials: 5
      n_warmup_steps: 300  # episodes before a trial can be pruned (epsilon still high before)
    params:
      optim.lr: tag(log, interval(1e-4, 3e-3))
      schedule.decay: tag(log, interval(2000, 40000))
      agent.target_update_period: tag(log, int(interval(100, 2000)))
      agent.batch_size: choice(32, 64, 128)
      agent.policy.gamma: choice(0.98, 0.99, 0.995)
      agent.n_step: choice(1, 3)
      agent.policy.double_dqn: choice(true, false)
