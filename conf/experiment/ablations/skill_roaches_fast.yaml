# @package _global_
# The roach skill at speed: experiment=ablations/dqn_fast_dr (the skill_roaches agent on 64 batched worlds,
# FullyConv [8, 16]) trained on reward=combat (damage dealt and taken at the game's exchange rate:
# the game's reward alone teaches the squad to keep away, benchmarks/results/minigame_learning/notes.md)
# for 500,000 env steps, about 8-14 min on 2 cores. Tested, like every skill, on the game's own score: the same
# agent as benchmarks/minigame_learning.py's task dr_dqn_fast_combat, 12.23 and 11.94 on seeds 0
# and 1 (skill_roaches: 9.21, 5.14, 0.40 on seeds 0-2). Same
# observation and action space as the other skills, so distill.py can give them one trunk.
#   python train.py experiment=ablations/skill_roaches_fast
defaults:
  - /experiment/ablations/dqn_fast_dr
  - override /reward: combat
  - _self_
train:
  max_steps: 500000
