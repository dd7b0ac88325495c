# Any registered gymnasium env with a discrete action space: env=gym env.id=CartPole-v1
defaults:
  - base_env
id: CartPole-v1
