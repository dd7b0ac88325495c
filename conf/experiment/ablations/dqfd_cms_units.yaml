# @package _global_
# CollectMineralShards with per-unit control, learned from demonstrations: experiment=ablations/dqfd_cms with
# action_space.per_unit=true (each step commands one marine, the two in turn; the façade reads them from
# feature_units) and env.channels=[turn_distance] (two more channels: every cell's closeness to
# the marine in turn and to the other), the expert sending the marine in turn to the nearest shard the
# other marine is not nearer to (env.target=unclaimed_neutral: 124 through this grid, against 88 for
# NearestShardExpert moving both as one; benchmarks/results/experts/cms_experts.md), and 10-step returns
# (agent.n_step=10, DQfD's n: 100.77 over 3 seeds against 93.83 one-step). 500,000 env steps, so the
# 640 demonstration episodes (136,960 steps) stay in the replay for the whole run. best.pt is chosen on
# 100 evaluation episodes, not 20 (a 20-episode mean's error is ~5 here): 98.64 / 106.31 / 101.45 on seeds
# 0-2 (mean 102.13) against 94.55 / 106.31 / 101.45.
# Same as benchmarks/minigame_learning.py's task cms_dqn_fast_dqfd_units_n10_ev100
# (benchmarks/results/minigame_learning/notes.md).
#   python train.py experiment=ablations/dqfd_cms_units
defaults:
  - /experiment/ablations/dqfd_cms
  - _self_
env:
  use_feature_units: true
  target: unclaimed_neutral
  channels: [turn_distance]
action_space:
  per_unit: true
agent:
  n_step: 10
train:
  max_steps: 500000
eval:
  episodes: 100
