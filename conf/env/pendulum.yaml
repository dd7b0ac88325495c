# The report's Pendulum: torque cw / none / ccw, +1 per step while upright, 1500-step limit.
defaults:
  - base_env
id: sc2hrl/ToyPendulum-v0
kwargs:
  upright_angle: 0.3   # radians from the top counted as upright
expert:
  _target_: sc2hrl.agents.experts.PendulumExpert
