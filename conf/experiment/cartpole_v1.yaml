# @package _global_
# gymnasium's CartPole-v1 (500 steps): PPO as CleanRL's ppo.py runs it, 492.9 and 500.0 on 2 seeds (100 test
# episodes; CleanRL: 488.75 +- 18.40). About 2 min on 2 cores.
#   python train.py experiment=cartpole_v1
defaults:
  - override /env: gym
  - override /network: actor_critic
  - override /replay: null
  - override /schedule: null
  - override /agent: ppo
  - _self_
env:
  num_envs: 4
agent:
  anneal_steps: 500000
network:
  shared: false
train:
  episodes: 1000000
  max_steps: 500000
  model_save_period: 500
eval:
  every_episodes: 250
  episodes: 20
  num_envs: 4
