# @package _global_
# The report's grid agent: DQN over Move_screen to the cells of an 84 x 64 grid with the
# `distance` reward and FullyConv (one Q value per cell) on an 84 x 64 observation, uint8
# replay; hyperparameters of its MoveToBeacon run (FACTS section 1: batch 32, lr 1e-4,
# eps 0.95 -> 0.05 over 80000 steps). Replay 5e4 here (the report's 1.5e6 needs 7.7 GiB with
# replay_frames, 15 GiB without).
#   python train.py agent=grid env=move2beacon            (action_space=grid20 for the coarse grid)
# Needs train.yaml to list `agent` after network/optim/action_space/reward.
defaults:
  - dqn@agent
  - override /action_space: grid
  - override /reward: distance
  - override /network: fully_conv
  - _self_

agent:
  batch_size: 32
  eps_start: 0.95
  eps_end: 0.05
  eps_decay: 80000
  target_update_period: 5
  target_update_unit: episodes
  replay_capacity: 50000
  replay_dtype: uint8
  replay_frames: true       # each screen stored once: ~1 frame per transition instead of 2
  learning_starts: 1000
optim:
  lr: 1.0e-4
network:
  grid: ["${action_space.rows}", "${action_space.cols}"]   # one Q value per action cell
env:
  observation:
    height: 64
    width: 84
