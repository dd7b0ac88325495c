# The report's Acrobot: torque -1/0/+1, -1 per step (0 when terminal), 1500-step limit.
defaults:
  - base_env
id: sc2hrl/ToyAcrobot-v0
expert:
  _target_: sc2hrl.agents.experts.AcrobotExpert
