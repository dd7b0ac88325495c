# @package _global_
# DefeatRoaches: the squad stutter-steps, learned from demonstrations, 47.24 (worst seed 46.34) on 3 seeds,
# 100 test episodes; SC2LE FullyConv 100, DeepMind's human 41. 64 batched worlds, 500k env steps at step_mul 2
# (960 agent steps an episode), about 28 min on 2 cores.
# The 20 x 20 Attack_screen grid with a no-op, a retreat (Move_screen 3 world units away from the roaches)
# and clicks snapped onto the nearest roach pixel; env.channels=[order, weapon, target] (the last command's
# cell, the share of marines whose weapon is ready, the roach the last click landed on); the roaches' hit
# points in 4 levels; reward=combat (damage dealt and taken; the score stays the game's); KiteExpert plays
# the first 192 episodes, kept in the replay and imitated through DQfD's margin; best.pt chosen on 100
# evaluation episodes.
#   python train.py experiment=defeat_roaches
defaults:
  - override /env: defeat_roaches
  - override /network: fully_conv
  - override /action_space: grid20
  - override /reward: combat
  - override /replay: frames
  - override /agent: grid
  - _self_
env:
  step_mul: 2
  use_feature_units: true
  observation:
    _target_: sc2hrl.envs.objectives.ObjectiveChannels
    height: 20
    width: 20
    objective: enemies
    hp_levels: 4
    army_reach: 0
  channels: [order, weapon, target]
  expert:
    _target_: sc2hrl.agents.minigame_experts.KiteExpert
    target: kill_time
  num_envs: 64
  batched: true
agent:
  batch_size: 64
  learning_starts: 5000
  train_frequency: 32
  target_update_period: 4000
  target_update_unit: steps
  supervised_episodes: 192
  policy:
    gamma: 0.9
    margin: 0.8
network:
  channels: [8, 16]
optim:
  lr: 0.001
action_space:
  function: Attack_screen
  noop: true
  snap_to_enemy: true
  retreat: true
replay:
  capacity: 500000
schedule:
  decay: 60000.0
train:
  episodes: 1000000
  max_steps: 500000
  model_save_period: 128
eval:
  every_episodes: 128
  episodes: 100
  num_envs: 10
num_threads: 2
