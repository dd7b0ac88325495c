# @package _global_
# HDRLN with a DSN array: the controller chooses among 4 compass attack-moves and three frozen
# skills trained on the minigames (experiment=ablations/skill_beacon, skill_shards, skill_roaches; the run
# directories below are where benchmarks/hierarchy.py trains them).
#   python train.py experiment=ablations/hdrln_array [agent.skills.runs=[<beacon run>,<shards run>,<roaches run>]]
defaults:
  - /experiment/ablations/hdrln_flat
  - _self_
agent:
  # a skill may start only where its objective is on screen, and each decision costs 0.3 in the
  # controller's return (Harb et al. 2018): without them the greedy controller loops on one-step
  # choices and the gain over the flat DQN fell to 1.16x / 1.01x on a seed
  # (benchmarks/results/hierarchy/notes.md, section 4; benchmarks/results/hierarchy/
  # hierarchy_dqfd_ablations.md, ablation deliberation_sets_0.3)
  initiation_sets: true
  deliberation_cost: 0.3
  skills:
    kind: array
    runs:
      - benchmarks/results/runs/hierarchy/s0/skill_beacon
      - benchmarks/results/runs/hierarchy/s0/skill_shards
      - benchmarks/results/runs/hierarchy/s0/skill_roaches
