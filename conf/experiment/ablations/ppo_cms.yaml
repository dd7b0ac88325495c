# @package _global_
# PPO on CollectMineralShards at speed: the settings of experiment=ablations/ppo_m2b (64 batched worlds,
# a narrow FullyConv with spatial logits over a 20 x 20 Move_screen grid, one epoch of 4
# minibatches per 2,048-transition rollout, 2 torch threads) on the shards' objective
# observation (own units + the shards, 20 x 20, as experiment=ablations/skill_shards); gamma 0.99, since a
# new set of 20 shards appears only once the last one is picked up. The game's own reward.
#   python train.py experiment=ablations/ppo_cms
defaults:
  - /experiment/ablations/ppo_m2b
  - override /env: collect_mineral_shards
  - _self_

env:
  observation:
    objective: shards
agent:
  gamma: 0.99
train:
  max_steps: 2000000
  model_save_period: 1280
eval:
  every_episodes: 1280       # every 307,200 env steps
