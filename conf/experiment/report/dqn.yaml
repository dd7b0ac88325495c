# @package _global_
# The 2019 report's learning rule, shared by every report/* experiment: plain DQN (no Double DQN),
# the squared TD error, no gradient clipping, the target network copied every N *episodes*
# (FACTS section 1: "Target network copied every target_update_period EPISODES"), saves every
# N episodes. Not a run by itself: the report/* files list it first and set their table's values.
defaults:
  - override /optim: adam
  - override /schedule: exponential    # eps = end + (start - end) * exp(-n / decay), the report's formula
agent:
  target_update_unit: episodes
  policy:
    double_dqn: false
    loss: mse
    grad_clip: 0.0
