# @package _global_
# Our CollectMineralShards grid agent: the skill observation (own units and the shards only,
# 20 x 20; sc2hrl.envs.objectives.ObjectiveChannels), FullyConv with one Q value per cell of a
# 20 x 20 Move_screen grid, the game's reward (+1 per shard), gamma 0.9, fast epsilon decay.
# experiment=ablations/skill_shards is the same agent with a 40-episode budget.
#   python train.py experiment=ablations/best_grid_cms
defaults:
  - /experiment/ablations/skill_shards
  - _self_
schedule:
  decay: 4000
replay:
  capacity: 50000
train:
  episodes: 150
  model_save_period: 25
eval:
  every_episodes: 25
  episodes: 10
