# @package _global_
# HDRLN with the distilled multi-skill network: one student (shared trunk, one head per skill)
# distilled from the three skills of hdrln_array by
#   python distill.py skills=[<beacon run>,<shards run>,<roaches run>]
#   python train.py experiment=ablations/hdrln_distilled [agent.skills.student=<distill run>]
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
    kind: distilled
    student: benchmarks/results/runs/hierarchy/s0/student
