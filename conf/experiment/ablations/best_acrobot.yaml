# @package _global_
# Our best Acrobot settings (benchmarks/toy_learning.py); best.pt by greedy evaluation.
# (Tried and worse here: 3-step returns (~-83), batch 128 + 256-wide net (greedy policy stalls).)
defaults:
  - override /env: acrobot
  - override /agent: dqn
  - override /network: mlp
  - override /optim: adam
agent:
  batch_size: 64
  target_update_period: 500
  target_update_unit: steps
  learning_starts: 1000
schedule:
  start: 1.0
  end: 0.01
  decay: 10000
replay:
  capacity: 100000
optim:
  lr: 5.0e-4
network:
  hidden: [128, 128]
train:
  episodes: 1000
  max_steps: 80000
  model_save_period: 50
eval:
  every_episodes: 20
  episodes: 20
