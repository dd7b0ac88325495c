# @package _global_
# The report's compass agent: DQN over 4 compass moves with the `diff` reward and the report's
# one minigame network (network=report_conv: 3 conv + 3 FC), uint8 replay; hyperparameters of its MoveToBeacon run (FACTS section 1 appendix: batch 32,
# lr 2e-4, eps 0.95 -> 0.05 over 80000 steps). Its replay of 1e6 screens needs 3.9 GiB, so the
# preset keeps 1e5 (experiment=report/compass_m2b restores 1e6).
#   python train.py agent=report_compass env=move2beacon   (experiment=report/compass_m2b: the full run)
# Needs train.yaml to list `agent` after network/optim/action_space/reward (Hydra applies a
# group file's `override` only to groups listed before it).
defaults:
  - dqn@agent
  - override /action_space: compass
  - override /reward: diff
  - override /network: report_conv   # the report's one network for all minigames (3 conv + 3 FC)
  - override /replay: frames
  - _self_

agent:
  batch_size: 32
  target_update_period: 5
  target_update_unit: episodes
  learning_starts: 1000
schedule:
  start: 0.95
  end: 0.05
  decay: 80000
replay:
  capacity: 100000
  obs_dtype: uint8       # screens are small integers: 4x less memory than float32
optim:
  lr: 2.0e-4
