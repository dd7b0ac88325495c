# @package _global_
# The generic SC2LE agent (experiment=sc2le: FullyConv over pysc2's full action space, the game's score
# alone, 64 batched worlds, a 16 x 16 screen) learned by A2C at Reaver's settings (agent=a2c) instead of PPO.
#   python train.py experiment=sc2le_a2c env=<map>
defaults:
  - sc2le
  - _self_
# sc2le sets PPO's values on the agent after the agent group: A2C's (conf/agent/a2c.yaml) again here.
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
  eps: 1.0e-8
