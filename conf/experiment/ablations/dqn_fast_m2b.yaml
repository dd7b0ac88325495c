# @package _global_
# experiment=ablations/best_grid_m2b (MoveToBeacon) at the speed settings of conf/experiment/ablations/overlay/dqn_fast.yaml.
#   python train.py experiment=ablations/dqn_fast_m2b
defaults:
  - /experiment/ablations/best_grid_m2b
  - /experiment/ablations/overlay/dqn_fast
  - _self_
