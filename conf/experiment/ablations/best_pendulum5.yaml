# @package _global_
# Our best Pendulum settings (benchmarks/toy_learning.py): the five-torque variant, with the
# scripted swing-up expert acting in the first 4 episodes (the report's supervised mode) so the
# replay holds upright states from the start; best.pt by greedy evaluation.
defaults:
  - override /env: pendulum5
  - override /agent: dqn
  - override /network: mlp
  - override /optim: adam
agent:
  batch_size: 64
  target_update_period: 500
  target_update_unit: steps
  learning_starts: 1000
  supervised_episodes: 4
schedule:
  start: 1.0
  end: 0.01
  decay: 20000
replay:
  capacity: 200000
optim:
  lr: 5.0e-4
network:
  hidden: [128, 128]
train:
  episodes: 1000
  max_steps: 90000
  model_save_period: 10
eval:
  every_episodes: 4
  episodes: 8
