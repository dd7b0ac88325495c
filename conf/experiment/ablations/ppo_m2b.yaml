# @package _global_
# PPO on MoveToBeacon at speed: 64 worlds in the batched engine core, the objective observation
# (own units + the beacon, 20 x 20, as experiment=ablations/skill_beacon), Move_screen to a 20 x 20 grid,
# spatial logits straight from a narrow FullyConv map ([8, 16]: the update is ~70% of the time at
# [16, 32] with 4 epochs, profiled with pyinstrument), one epoch of 4 minibatches
# per rollout and 2 torch threads (2 epochs: 1,565 env steps/s, 2 threads: 1,914, 1 epoch + 2
# threads: 2,943, 32k-step runs one after the other on a 2-core machine; with 1 epoch the
# 100-episode test score was 26.18, with 2 epochs 26.22); the game's own sparse reward.
#   python train.py experiment=ablations/ppo_m2b
defaults:
  - override /env: move2beacon
  - override /agent: ppo
  - override /action_space: grid20
  - override /reward: sparse
  - _self_

env:
  observation:
    _target_: sc2hrl.envs.objectives.ObjectiveChannels
    objective: beacon
    height: 20
    width: 20
  num_envs: 64
  batched: true
network:
  kind: fully_conv
  channels: [8, 16]
  kernels: [5, 3]
  grid: [20, 20]
agent:
  rollout_steps: 32          # 64 x 32 = 2048 transitions per update
  epochs: 1
  minibatches: 4
  gamma: 0.95
  entropy_coef: 0.01
num_threads: 2               # the update's convolutions on both cores
optim:
  lr: 5.0e-4
train:
  episodes: 100000
  max_steps: 600000
  model_save_period: 640
eval:
  every_episodes: 640        # 10 evaluations per 1M steps... every 640 episodes = 153,600 steps
  episodes: 20
  num_envs: 10
