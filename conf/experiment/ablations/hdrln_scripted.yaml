# @package _global_
# HDRLN with scripted skills (straight to the beacon, the nearest shard, the weakest enemy): a
# reference for what the controller can get out of perfect-enough skills.
#   python train.py experiment=ablations/hdrln_scripted
defaults:
  - /experiment/ablations/hdrln_flat
  - _self_
agent:
  skills:
    kind: scripted
