# @package _global_
# experiment=ablations/best_grid_cms (CollectMineralShards) at the speed settings of conf/experiment/ablations/overlay/dqn_fast.yaml.
#   python train.py experiment=ablations/dqn_fast_cms
defaults:
  - /experiment/ablations/best_grid_cms
  - /experiment/ablations/overlay/dqn_fast
  - _self_
