# @package _global_
# The 2019 report's Pendulum run (its appendix): gamma 0.99, batch 128, lr 1e-4,
# eps 0.95 -> 0.01 over 40000 steps, target every 5 episodes, save every 50, replay 2e6,
# 3000 episodes, 50 test episodes every 300. Test the best model with
#   python evaluate.py run=<run dir> checkpoint=best episodes=1000
defaults:
  - override /env: pendulum
  - override /agent: dqn
  - override /network: mlp
  - override /optim: adam
agent:
  batch_size: 128
  target_update_period: 5
  target_update_unit: episodes
  policy:
    gamma: 0.99
    double_dqn: false
    loss: mse
schedule:
  start: 0.95
  end: 0.01
  decay: 40000
replay:
  capacity: 2000000
optim:
  lr: 1.0e-4
train:
  episodes: 3000
  model_save_period: 50
eval:
  every_episodes: 300
  episodes: 50
