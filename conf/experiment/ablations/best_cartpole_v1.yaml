# @package _global_
# Gymnasium's CartPole-v1 (2 actions, 500 steps) at its fastest in wall time: the rolling mean of
# 20 training episodes reaches 475 in 10-21 s of training on one CPU core, 4 of 5 seeds within
# 15 s (benchmarks/dqn_speed.py --seeds 5, 'ours (best)').
# Four envs per batched forward pass; 2 steps of batch 512 per 16 env steps (twice rl-zoo's
# sampled rows per env step in a quarter of its gradient steps); 3-step returns, Double DQN, a
# short exploration and a target copy every 250 steps.
# Tried and worse in tuning on seeds 0-7 (train.py runs, not a committed benchmark): a [64, 64]
# net (5-7 of 8 reach it, by lr, Double DQN and final epsilon), lr 1e-3 with 4 steps per 16 (5 of
# 8, slower), gamma 0.98 (3 of 8), 8 envs (3 of 8), batch 64-256 with more steps (slower in wall
# time), rl-zoo's own settings (never in 40k steps).
defaults:
  - override /env: gym
  - override /agent: dqn
  - override /network: mlp
  - override /optim: adam
  - override /schedule: linear
env:
  id: CartPole-v1
  num_envs: 4
agent:
  batch_size: 512
  train_frequency: 16
  gradient_steps: 2
  n_step: 3
  learning_starts: 1000
  target_update_period: 250
  target_update_unit: steps
  policy:
    double_dqn: true
    loss: huber
    grad_clip: 10
    gamma: 0.99
schedule:
  start: 1.0
  end: 0.001
  decay: 5000
replay:
  capacity: 100000
optim:
  lr: 3.0e-3
  eps: 1.0e-8
network:
  hidden: [128, 128]
train:
  episodes: 100000
  max_steps: 40000
