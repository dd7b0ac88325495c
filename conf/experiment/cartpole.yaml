# @package _global_
# CartPole, the report's toy (3 normalised actions, 1500-step limit): DQN, 1500 in every one of 1000 test episodes.
# About 10 s on 2 cores. Double DQN, Huber loss, target copied every 500 steps; best.pt chosen by a greedy
# evaluation every 5 episodes (20 episodes), training stops once one of them is perfect.
#   python train.py experiment=cartpole
defaults:
  - _self_
agent:
  batch_size: 64
  target_update_period: 500
  target_update_unit: steps
optim:
  lr: 0.0005
schedule:
  start: 1.0
  decay: 5000.0
train:
  episodes: 1000
  max_steps: 100000
eval:
  every_episodes: 5
  episodes: 20
  stop_above: 1500.0
