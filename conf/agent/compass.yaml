# @package _global_
# A compass agent that learns MoveToBeacon in a few minutes on 2 CPU cores
# (benchmarks/results/minigame_learning/notes.md, "Learning check"). `agent=report_compass` is the
# 2019 report's preset (single player_relative layer, SmallConv, weight-1 `diff`, eps decay 80000),
# which barely learns in that budget.
#   python train.py agent=compass env=move2beacon
# What makes it learn:
# - an egocentric observation (sc2hrl.envs.observations.Egocentric): the army is always the
#   centre cell, so a unit's cell IS its offset from the army and Q(s, a) is almost linear in it;
# - 8 compass directions (diagonals of the same length): the straight path instead of a
#   Manhattan one (scripted expert 21-22 beacons with 4, 24-27 with 8);
# - `diff` shaping weight 20 (at weight 1 it is at most 0.042 per step) with gamma 0.5 (the
#   shaped reward is almost immediate), a fast epsilon decay, an MLP.
# Needs train.yaml to list `agent` after network/optim/action_space/reward (Hydra applies a
# group file's `override` only to groups listed before it).
defaults:
  - dqn@agent
  - override /action_space: compass
  - override /reward: diff
  - override /network: mlp
  - override /replay: frames
  - _self_

env:
  observation:
    _target_: sc2hrl.envs.observations.Egocentric
    height: 21              # 21 x 29 cells of 4 x 4 px over twice the playable area
    width: 29
    channels: [self, neutral, enemy]
    span: 2.0
action_space:
  directions: 8
reward:
  weight: 20.0
network:
  hidden: [256, 256]
agent:
  batch_size: 64
  learning_starts: 500
  train_frequency: 2
  target_update_period: 250
  target_update_unit: steps
  policy:
    gamma: 0.5
schedule:
  start: 0.95
  end: 0.05
  decay: 2000
replay:
  capacity: 50000
  obs_dtype: uint8
optim:
  lr: 1.0e-3
train:
  episodes: 60              # 14400 steps, about 2 min on 2 cores; ~24 beacons per episode from the 30th
eval:
  every_episodes: 20        # greedy test episodes on schedule (results/train_evaluations.csv, best.pt)
  episodes: 10
