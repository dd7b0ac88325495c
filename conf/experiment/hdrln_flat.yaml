# @package _global_
# The complex domain's flat baseline: the HDRLN controller with no skills, i.e. a DQN over the
# same 4 compass attack-moves, same network, hyperparameters and budget as the hierarchical runs.
#   python train.py experiment=hdrln_flat            (benchmarks/hierarchy.py runs all hdrln_*)
defaults:
  - override /env: complex_domain
  - override /agent: hdrln
env:
  observation:
    height: 32
    width: 32
agent:
  skills:
    kind: none
train:
  episodes: 100000
  max_steps: 24000         # the same env-step budget for every hdrln_* experiment
  model_save_period: 25
