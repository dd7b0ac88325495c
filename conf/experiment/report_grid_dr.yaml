# @package _global_
# The report's grid agent on DefeatRoaches: Attack_screen to one of 20 x 20 cells. It reached ~30
# per episode on average (max 250). Its hyperparameters for this map are not in the report; these
# are the grid agent's (batch 32, lr 1e-4, eps 0.95 -> 0.05 over 80000 steps) with the game's own
# (sparse) reward, since a distance to "the" roach means little once the fight starts.
defaults:
  - override /env: defeat_roaches
  - override /agent: grid
  - override /action_space: grid20
  - override /reward: sparse
action_space:
  function: Attack_screen
replay:
  capacity: 200000
train:
  episodes: 30000
  model_save_period: 500
eval:
  every_episodes: 3000
  episodes: 50
