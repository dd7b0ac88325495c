# The report's CartPole: actions push left / no-op / push right, +1 per step, 1500-step limit.
defaults:
  - base_env
id: sc2hrl/ToyCartPole-v0
expert:
  _target_: sc2hrl.agents.experts.CartPoleExpert
