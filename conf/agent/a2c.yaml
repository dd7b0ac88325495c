# @package _global_
# A2C (Mnih et al. 2016, synchronous): PPOAgent with one pass of one minibatch over each rollout.
# The first gradient step of a rollout sees a probability ratio of exactly 1, where the clipped
# surrogate's gradient is the policy gradient, -A * grad log pi, and the clipped value loss is the
# plain one: so one epoch of one minibatch IS A2C's update. GAE with lambda = 1 is A2C's n-step
# return (bootstrapped from the value at the rollout's end) minus the value.
# The values are Reaver's (its sc2/base.gin): Adam lr 7e-4, entropy 1e-3, 16-step rollouts,
# gradient norm 10, advantages not normalised; Reaver's value loss value_coef * (V - R)^2 with
# value_coef 0.5 is ours at value_coef 1.0 (ours carries the 0.5 inside).
#   python train.py agent=a2c env=gym env.id=CartPole-v1 env.num_envs=8 train.max_steps=500000
#   python train.py experiment=sc2le_a2c env=<map>      # the generic SC2LE agent learned by A2C
defaults:
  - base_ppo@agent
  - override /network: actor_critic
  - override /replay: null
  - override /schedule: null
  - _self_

agent:
  rollout_steps: 16
  epochs: 1
  minibatches: 1
  gae_lambda: 1.0
  normalize_advantages: false
  clip_value: false
  value_coef: 1.0
  entropy_coef: 0.001
  max_grad_norm: 10.0

optim:
  lr: 7.0e-4
  eps: 1.0e-8   # TensorFlow's Adam default, which Reaver ran with
