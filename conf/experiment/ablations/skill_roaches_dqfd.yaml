# @package _global_
# The roach skill from demonstrations: experiment=ablations/skill_roaches_fast (dqn_fast_dr on reward=combat,
# 64 batched worlds) with FocusFireExpert's first 1280 episodes (20 per world) imitated through DQfD's
# large-margin loss and kept in a replay of 500,000. Unlike experiment=ablations/dqfd_dr it has neither the
# grid's no-op nor the order channel, so its observation and action space are those of the other skills
# (the hierarchy's skills share them; distill.py gives them one trunk).
# Same as benchmarks/minigame_learning.py's task dr_dqn_fast_combat_dqfd: about 15 min on 2 cores.
#   python train.py experiment=ablations/skill_roaches_dqfd
defaults:
  - /experiment/ablations/skill_roaches_fast
  - _self_
agent:
  supervised_episodes: 1280
  policy:
    margin: 0.8
replay:
  capacity: 500000
