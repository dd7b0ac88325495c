# @package _global_
# Our best CartPole settings (benchmarks/toy_learning.py): faster learning than the report's
# (lr 5e-4, target copied every 500 steps, eps decay 5000 steps). DQN on CartPole passes through
# near-perfect policies and out again, so a greedy evaluation every 5 episodes (20 test episodes)
# picks best.pt, which is then tested on 1000 episodes.
defaults:
  - override /env: cartpole
  - override /agent: dqn
  - override /network: mlp
  - override /optim: adam
agent:
  batch_size: 64
  target_update_period: 500
  target_update_unit: steps
  learning_starts: 1000
  policy:
    double_dqn: true
    loss: huber
schedule:
  start: 1.0
  end: 0.01
  decay: 5000
replay:
  capacity: 100000
optim:
  lr: 5.0e-4
network:
  hidden: [128, 128]
train:
  episodes: 1000
  max_steps: 100000
  model_save_period: 50
eval:
  every_episodes: 5
  episodes: 20
  stop_above: 1500       # the maximum: stop once 20 greedy episodes all last 1500 steps
