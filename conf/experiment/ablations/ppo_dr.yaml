# @package _global_
# PPO on DefeatRoaches at speed: the settings of experiment=ablations/ppo_m2b (64 batched worlds, a narrow
# FullyConv with spatial logits over a 20 x 20 grid, one epoch of 4 minibatches per
# 2,048-transition rollout, 2 torch threads) with Attack_screen on the grid (attacking a cell
# that holds a roach attacks that roach: focus fire) and the enemies' objective observation with
# a third channel of their hit points in 4 levels (which roach is weakest); gamma 0.99. The
# game's own reward (+10 per roach, -1 per marine).
#   python train.py experiment=ablations/ppo_dr
defaults:
  - /experiment/ablations/ppo_m2b
  - override /env: defeat_roaches
  - _self_

env:
  observation:
    objective: enemies
    hp_levels: 4
action_space:
  function: Attack_screen
agent:
  gamma: 0.99
train:
  max_steps: 2000000
  model_save_period: 1280
eval:
  every_episodes: 1280
