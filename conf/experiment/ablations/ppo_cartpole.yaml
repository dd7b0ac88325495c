# @package _global_
# PPO on gymnasium's CartPole-v1 with CleanRL ppo.py's defaults (4 envs, 128 steps per rollout,
# 4 epochs of 4 minibatches, lr 2.5e-4 annealed to 0, gamma 0.99, GAE lambda 0.95, clip 0.2,
# entropy 0.01, value 0.5, grad norm 0.5, 500k env steps; separate 64-64 tanh actor and critic
# MLPs: network.shared=false). CleanRL's published figure for this run:
# 488.75 +- 18.40 average episodic return (docs/rl-algorithms/ppo.md, 3 seeds).
#   python train.py experiment=ablations/ppo_cartpole
defaults:
  - override /env: gym
  - override /agent: ppo
  - _self_

env:
  id: CartPole-v1
  num_envs: 4
network:
  shared: false
agent:
  rollout_steps: 128
  epochs: 4
  minibatches: 4
  anneal_steps: 500000
optim:
  lr: 2.5e-4
train:
  episodes: 1000000
  max_steps: 500000
  model_save_period: 500
eval:
  every_episodes: 250
  episodes: 20
  num_envs: 4
