# @package _global_
# The complex domain's flat baseline over the skills' own primitive action: a DQN attack-moving the army
# to any cell of the skills' 20 x 20 grid (FullyConv: one Q value per cell) on the skills' 20 x 20 view,
# with the budget and replay of the hierarchical runs; learning rate, epsilon decay, target period, n-step
# returns and double DQN from trial 1 of a 10-trial study of sweep=dqn_preset on validation episodes
# (benchmarks/results/sweep_dqn_grid_complex/). benchmarks/hierarchy.py's `flat_grid`.
#   python train.py experiment=hdrln_flat_grid
defaults:
  - override /env: complex_domain
  - override /network: fully_conv
  - override /action_space: grid20
  - override /reward: sparse
  - override /schedule: linear
  - override /replay: frames
  - override /agent: dqn
  - _self_
env:
  observation:
    height: 20
    width: 20
  num_envs: 32
  batched: true
agent:
  batch_size: 64
  learning_starts: 5000
  train_frequency: 16
  target_update_period: 636
  target_update_unit: steps
  n_step: 3
  policy:
    double_dqn: false
action_space:
  function: Attack_screen   # an attack-move reaches a beacon or a shard as a move does, and fights on the way
network:
  channels: [8, 16]
  grid: [20, 20]
optim:
  lr: 0.002329262676497441
replay:
  capacity: 100000
schedule:
  decay: 23077.61365470946
train:
  episodes: 100000
  max_steps: 200000
  model_save_period: 320
num_threads: 2
