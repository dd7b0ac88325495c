# Pendulum with five torque levels [-1, -0.5, 0, 0.5, 1] (the report's suggestion).
defaults:
  - base_env
id: sc2hrl/ToyPendulum5-v0
kwargs:
  upright_angle: 0.3
expert:
  _target_: sc2hrl.agents.experts.PendulumExpert
