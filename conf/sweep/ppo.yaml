# @package _global_
# PPO's search space (agent=ppo): learning rate, entropy bonus, clip range and GAE lambda, with the
# same sweeper, sampler and pruner settings as lr_eps_decay.yaml (each periodic evaluation goes to
# the pruner through the train loop's callback, as for the DQN).
#   python train.py -m +sweep=ppo                     # PPO on CartPole (env=cartpole default)
#   python train.py -m +sweep=ppo env=acrobot hydra.sweeper.n_trials=50
# Results: multirun/sweeps/ppo-<env>/.
defaults:
  - override /agent: ppo
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe
  - override /hydra/sweeper/pruner: median

train:
  episodes: 500
eval:
  every_episodes: 50
  episodes: 10

hydra:
  sweep:
    dir: multirun/sweeps/ppo-${hydra.runtime.choices.env}
  sweeper:
    study_name: ppo-${hydra.runtime.choices.env}
    direction: maximize
    n_trials: 24
    n_jobs: 1
    sampler:
      seed: 0
      n_startup_trials: 8
    pruner:
      n_startup_trials: 4
      n_warmup_steps: 150
    params:
      optim.lr: tag(log, interval(1e-5, 3e-3))
      agent.entropy_coef: tag(log, interval(1e-4, 1e-1))
      agent.clip: interval(0.1, 0.3)
      agent.gae_lambda: interval(0.8, 0.99)
