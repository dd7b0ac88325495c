# @package _global_
# Our best compass agent on MoveToBeacon: the `agent=compass` preset (egocentric 21 x 29 window,
# 8 compass directions, MLP, `diff` weight 20, gamma 0.5) for 30 episodes (7200 steps, about a
# minute on 2 CPU cores); 24.3 beacons per greedy episode after it, the scripted 8-direction
# expert's 24.9 (benchmarks/results/minigame_learning/notes.md, "Learning check").
#   python train.py experiment=ablations/best_compass_m2b
defaults:
  - override /env: move2beacon
  - override /agent: compass
train:
  episodes: 30
  model_save_period: 10
eval:
  every_episodes: 30
  episodes: 20
  num_envs: 4
