# @package _global_
# Our MoveToBeacon grid agent: the skill observation (own units and the beacon only, 20 x 20;
# sc2hrl.envs.objectives.ObjectiveChannels), FullyConv with one Q value per cell of a 20 x 20
# Move_screen grid, the game's sparse reward, fast epsilon decay: experiment=ablations/skill_beacon with
# greedy tests every 10 episodes (best.pt). The single player_relative layer learned more slowly
# (19.3 after 150 episodes; benchmarks/results/minigame_learning/notes.md).
#   python train.py experiment=ablations/best_grid_m2b
defaults:
  - /experiment/ablations/skill_beacon
  - _self_
