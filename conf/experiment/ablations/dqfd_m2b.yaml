# @package _global_
# MoveToBeacon learned from demonstrations (DQfD, Hester et al. 2018) at speed: experiment=ablations/dqn_fast_m2b
# (64 batched worlds, FullyConv [8, 16] over the skill_beacon observation and 20 x 20 Move_screen grid)
# with the report's supervised mode: env.expert (MoveToBeaconExpert, 25-28 through the grid) plays the
# first 320 episodes (5 per world, 76,800 env steps), and DQfD's large-margin loss on those transitions
# makes the greedy action the expert's; the replay keeps them for the whole run. Without them the same
# agent oscillates between two cells (mtb_dqn_fast: 0.78 and 15.38 on seeds 0 and 1).
# Same as benchmarks/minigame_learning.py's task mtb_dqn_fast_dqfd
# (benchmarks/results/minigame_learning/notes.md): about 3 min for
# 300,000 env steps on 2 cores. Same observation and action space as the other skills (a beacon skill).
#   python train.py experiment=ablations/dqfd_m2b
defaults:
  - /experiment/ablations/dqn_fast_m2b
  - _self_
agent:
  supervised_episodes: 320
  policy:
    margin: 0.8
replay:
  capacity: 300000
train:
  max_steps: 300000
