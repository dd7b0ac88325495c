# @package _global_
# experiment=ablations/best_grid_dr (DefeatRoaches) at the speed settings of conf/experiment/ablations/overlay/dqn_fast.yaml.
#   python train.py experiment=ablations/dqn_fast_dr
defaults:
  - /experiment/ablations/best_grid_dr
  - /experiment/ablations/overlay/dqn_fast
  - _self_
