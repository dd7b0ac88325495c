# @package _global_
# Our DefeatRoaches grid agent: the skill observation (own units and the enemies only, 20 x 20),
# FullyConv over a 20 x 20 Attack_screen grid, the game's reward (+10 per roach, -1 per marine).
# experiment=ablations/skill_roaches is the same agent with a 250-episode budget.
#   python train.py experiment=ablations/best_grid_dr
defaults:
  - /experiment/ablations/skill_roaches
  - _self_
schedule:
  decay: 4000
replay:
  capacity: 50000
train:
  episodes: 600
  model_save_period: 100
eval:
  every_episodes: 100
  episodes: 10
