# @package _global_
# HDRLN with a DSN array on the complex domain: the controller chooses among 4 compass attack-moves and the
# three trained skills of zoo/ (experiment=skill_beacon, skill_shards, skill_roaches; the shards skill
# commands the marine in turn: action_space.unit_commands); 200k env steps, about 10 min on 2 cores.
# A skill may start only where its objective is on screen, and each decision costs 0.3 in the controller's
# return (Harb et al. 2018). Other skills: agent.skills.runs=[<beacon run>,<shards run>,<roaches run>].
#   python train.py experiment=hdrln_array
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
    runs: [zoo/skill_beacon, zoo/skill_shards, zoo/skill_roaches]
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
