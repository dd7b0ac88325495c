# @package _global_
# The HDRLN agent (Tessler et al. 2016): a DQN controller choosing among compass primitives
# (attack-moves) and skills; a chosen skill runs until its objective leaves the screen or for
# agent.skills.max_steps steps, and the controller learns from skill transitions with gamma^k.
#   python train.py agent=hdrln env=complex_domain agent.skills.runs=[<mtb run>,<cms run>,<dr run>]
#   python train.py agent=hdrln env=complex_domain agent.skills.kind=distilled agent.skills.student=<distill run>
#   python train.py agent=hdrln env=complex_domain agent.skills.kind=scripted
# Needs train.yaml to list `agent` after network/optim/action_space/reward.
defaults:
  - base_hdrln@agent
  - override /action_space: targets
  - override /reward: sparse
  - override /network: small_conv
  - override /schedule: linear
  - _self_

agent:
  batch_size: 64
  target_update_period: 500
  target_update_unit: steps
  learning_starts: 500
  train_frequency: 4
  skills:
    kind: array
    max_steps: 40
  primitives:
    directions: 4
    length: 8
    function: Attack_screen
  policy:
    gamma: 0.99
schedule:
  start: 0.95
  end: 0.05
  decay: 5000
replay:
  capacity: 20000
  obs_dtype: uint8
optim:
  lr: 5.0e-4
env:
  info_screen: true     # the skills read the raw feature screen from each step's info
