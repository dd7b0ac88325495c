# @package _global_
# HDRLN with the distilled multi-skill network: as hdrln_array, the three skills being the heads of one
# student distilled from zoo/'s skills (zoo/student: python distill.py skills=[zoo/skill_beacon,...]).
# Another student: agent.skills.student=<distill run>.
#   python train.py experiment=hdrln_distilled
defaults:
  - override /env: complex_domain
  - override /network: small_conv
  - override /action_space: targets
  - override /reward: sparse
  - override /schedule: linear
  - override /agent: hdrln
  - _self_
env:
  use_feature_units: true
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
    kind: distilled
    student: zoo/student
  initiation_sets: true
  deliberation_cost: 0.3
action_space:
  unit_commands: true
replay:
  capacity: 100000
schedule:
  decay: 50000.0
train:
  episodes: 100000
  max_steps: 200000
  model_save_period: 320
num_threads: 2
