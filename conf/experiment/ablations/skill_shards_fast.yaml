# @package _global_
# The shards skill at speed: experiment=ablations/dqn_fast_cms (the skill_shards agent on 64 batched worlds,
# FullyConv [8, 16]) for 500,000 env steps, about 5 min on 2 cores: 58.7 and 64.3 on
# CollectMineralShards on seeds 0 and 1 (benchmarks/results/minigame_learning.md), against 42.6 and
# 32.7 for skill_shards' 40 episodes. Same observation and action space as the other skills.
#   python train.py experiment=ablations/skill_shards_fast
defaults:
  - /experiment/ablations/dqn_fast_cms
  - _self_
train:
  max_steps: 500000
