# @package _global_
# The complex domain's flat baseline: the HDRLN controller with no skills, a DQN over 4 compass attack-moves,
# with the observation, network, hyperparameters and 200k-env-step budget of the hierarchical runs (about 10
# min on 2 cores). benchmarks/hierarchy.py compares it with hdrln_array and hdrln_distilled.
#   python train.py experiment=hdrln_flat
defaults:
  - override /env: complex_domain
  - override /network: small_conv
  - override /action_space: targets
  - override /reward: sparse
  - override /schedule: linear
  - override /agent: hdrln
  - _self_
env:
  observation:
    height: 32
    width: 32
  num_envs: 32
  batched: true
agent:
  learning_starts: 5000
  train_frequency: 16
  target_update_period: 2000
  skills:
    kind: none
replay:
  capacity: 100000
schedule:
  decay: 50000.0
train:
  episodes: 100000
  max_steps: 200000
  model_save_period: 320
num_threads: 2
