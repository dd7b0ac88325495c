# @package _global_
# The hierarchy's roach skill: focus fire learned from demonstrations at step_mul 8 (no kiting: the complex
# domain runs at step_mul 8), 38.93 (worst 38.40) on 3 seeds of its minigame, over FocusFireExpert's 37.6.
# The 20 x 20 Attack_screen grid with snapped clicks, the roaches' hit points in 16 levels, reward=combat,
# FocusFireExpert's first 1280 episodes kept in the replay and imitated through DQfD's margin.
#   python train.py experiment=skill_roaches
defaults:
  - override /env: defeat_roaches
  - override /network: fully_conv
  - override /action_space: grid20
  - override /reward: combat
  - override /replay: frames
  - override /agent: grid
  - _self_
env:
  observation:
    _target_: sc2hrl.envs.objectives.ObjectiveChannels
    height: 20
    width: 20
    objective: enemies
    hp_levels: 16
    army_reach: 0
  num_envs: 64
  batched: true
agent:
  batch_size: 64
  learning_starts: 5000
  train_frequency: 32
  target_update_period: 4000
  target_update_unit: steps
  supervised_episodes: 1280
  policy:
    gamma: 0.9
    margin: 0.8
network:
  channels: [8, 16]
optim:
  lr: 0.001
action_space:
  function: Attack_screen
  snap_to_enemy: true
replay:
  capacity: 500000
schedule:
  decay: 60000.0
train:
  episodes: 1000000
  max_steps: 500000
  model_save_period: 640
eval:
  every_episodes: 640
  episodes: 100
  num_envs: 10
num_threads: 2
