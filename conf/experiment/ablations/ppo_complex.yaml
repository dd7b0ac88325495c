# @package _global_
# A flat PPO baseline on the complex domain (beacon, shards and roaches in three of four outer
# areas): experiment=ablations/ppo_m2b's agent (64 batched worlds, a narrow FullyConv with spatial logits
# over a 20 x 20 grid, one epoch of 4 minibatches per 2,048-transition rollout, 2 torch threads)
# with Attack_screen on the grid (an attack-move walks over shards and onto the beacon as well as
# fighting) and every unit kind in its own channel (UnitChannels: self, ally, neutral, enemy,
# selected, hit points), 20 x 20; gamma 0.99; the game's own reward.
#   python train.py experiment=ablations/ppo_complex
defaults:
  - override /env: complex_domain
  - override /agent: ppo
  - override /action_space: grid20
  - override /reward: sparse
  - _self_

env:
  observation:
    _target_: sc2hrl.envs.observations.UnitChannels
    height: 20
    width: 20
    hp_levels: 4
  num_envs: 64
  batched: true
action_space:
  function: Attack_screen
network:
  kind: fully_conv
  channels: [8, 16]
  kernels: [5, 3]
  grid: [20, 20]
agent:
  rollout_steps: 32
  epochs: 1
  minibatches: 4
  gamma: 0.99
  entropy_coef: 0.01
num_threads: 2
optim:
  lr: 5.0e-4
train:
  episodes: 1000000
  max_steps: 2000000
  model_save_period: 1280
eval:
  every_episodes: 1280
  episodes: 20
  num_envs: 10
