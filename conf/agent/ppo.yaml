# @package _global_
# PPO (sc2hrl.agents.ppo.PPOAgent.from_spec): clipped surrogate, GAE(lambda), value loss, entropy
# bonus, several epochs of minibatches per rollout, gradient clipping; every default in
# sc2hrl/config/schemas.py (PPOAgentConfig, CleanRL's values). An actor-critic network
# (network=actor_critic: kind=mlp, or kind=fully_conv with spatial logits as SC2LE's FullyConv),
# no replay and no epsilon schedule: it explores by sampling its policy.
#   python train.py agent=ppo env=gym env.id=CartPole-v1 env.num_envs=4 train.max_steps=500000
#   python train.py agent=ppo env=move2beacon action_space=grid20 network.kind=fully_conv network.grid=[20,20]
defaults:
  - base_ppo@agent
  - override /network: actor_critic
  - override /replay: null
  - override /schedule: null
  - _self_

optim:
  lr: 2.5e-4
  eps: 1.0e-5
