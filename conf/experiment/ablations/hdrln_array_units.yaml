# @package _global_
# HDRLN with a DSN array whose shards skill commands one marine at a time: experiment=ablations/hdrln_array with
# the per-unit CollectMineralShards agent (experiment=ablations/dqfd_cms_units, 102 on its minigame) as the shards
# skill. Its commands go to the marine in turn alone (action_space.unit_commands: the env selects that
# marine with select_point, and the whole army again before the next command to the army); the
# controller's moves and the other skills command the army as before. The run directories below are
# where `benchmarks/hierarchy.py --tag units --skills dqfd_m2b,dqfd_cms_units,skill_roaches_snap` trains them.
#   python train.py experiment=ablations/hdrln_array_units [agent.skills.runs=[<beacon run>,<per-unit shards run>,<roaches run>]]
defaults:
  - /experiment/ablations/hdrln_array
  - _self_
env:
  use_feature_units: true   # the façade's own units, their tags and selection (the batched core reads its own)
action_space:
  unit_commands: true
agent:
  skills:
    runs:
      - benchmarks/results/runs/hierarchy_units/s0/dqfd_m2b
      - benchmarks/results/runs/hierarchy_units/s0/dqfd_cms_units
      - benchmarks/results/runs/hierarchy_units/s0/skill_roaches_snap
