# @package _global_
# CollectMineralShards learned from demonstrations (DQfD, Hester et al. 2018) at speed:
# experiment=ablations/dqn_fast_cms (64 batched worlds, FullyConv [8, 16] over the skill_shards observation and
# 20 x 20 Move_screen grid) with the report's supervised mode: env.expert (NearestShardExpert, 80-94
# through the grid, both marines moved together as the agent moves them) plays the first 640 episodes
# (10 per world, 153,600 env steps), and DQfD's large-margin loss on those transitions makes the greedy
# action the expert's; the replay keeps them for the whole run.
# Same as benchmarks/minigame_learning.py's task cms_dqn_fast_dqfd
# (benchmarks/results/minigame_learning/notes.md): about 13 min
# for 1,000,000 env steps on 2 cores. Same observation and action space as the other skills.
#   python train.py experiment=ablations/dqfd_cms
defaults:
  - /experiment/ablations/dqn_fast_cms
  - _self_
agent:
  supervised_episodes: 640
  policy:
    margin: 0.8
replay:
  capacity: 500000
train:
  max_steps: 1000000
