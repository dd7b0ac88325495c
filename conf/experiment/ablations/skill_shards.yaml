# @package _global_
# A skill for the hierarchical agent: CollectMineralShards with the skill observation (own units
# and the shards only, 20 x 20), FullyConv Q map over a 20 x 20 grid of Move_screen, the game's
# reward (+1 per shard).
#   python train.py experiment=ablations/skill_shards
defaults:
  - override /env: collect_mineral_shards
  - override /agent: grid
  - override /action_space: grid20
  - override /reward: sparse
env:
  observation:
    _target_: sc2hrl.envs.objectives.ObjectiveChannels
    objective: shards
    height: 20
    width: 20
    hp_levels: 0            # the objective's hit points in this many levels (0: no such channel)
    army_reach: 0           # a channel of every cell's closeness to the army's centre (0: none)
agent:
  batch_size: 64
  learning_starts: 500
  train_frequency: 2
  target_update_period: 250
  target_update_unit: steps
  policy:
    gamma: 0.9
schedule:
  decay: 2000
replay:
  capacity: 20000
optim:
  lr: 1.0e-3
train:
  episodes: 40
  model_save_period: 10
eval:
  every_episodes: 10
  episodes: 10
  num_envs: 4
