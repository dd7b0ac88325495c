# @package _global_
# lr x eps_decay for the compass agent on MoveToBeacon (the report: lr 2e-4, eps decay 80000,
# ~21-22 beacons at best after 2000 episodes). Same sweeper settings as lr_eps_decay.yaml, ranges
# centred on the report's values and a MoveToBeacon budget.
#
#   python train.py -m +sweep=lr_eps_decay_compass
#   (the same as: python train.py -m env=move2beacon agent=compass +sweep=lr_eps_decay_compass)
#
# Results: multirun/sweeps/lr_eps_decay-move2beacon-compass/.
defaults:
  - lr_eps_decay
  - override /env: move2beacon
  - override /agent: compass

train:
  episodes: 600
eval:
  every_episodes: 100
  episodes: 10

hydra:
  sweeper:
    n_trials: 20
    pruner:
      n_warmup_steps: 200
    params:
      optim.lr: tag(log, interval(2e-5, 2e-3))
      schedule.decay: tag(log, interval(10000, 300000))
