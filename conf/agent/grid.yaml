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
  capacity: 50000
  obs_dtype: uint8
optim:
  lr: 1.0e-4
network:
  grid: ["${action_space.rows}", "${action_space.cols}"]   # one Q value per action cell
  # the grid's no-op and retreat, if any: one more Q value each
  extra_actions: "${sc2hrl.sum:${oc.select:action_space.noop,0},${oc.select:action_space.retreat,0}}"
env:
  observation:
    height: 64
    width: 84
