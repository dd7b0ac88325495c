# @package _global_
# The report's grid agent on MoveToBeacon: Move_screen to one of 84 x 64 cells, `distance`
# reward, batch 32, lr 1e-4, eps 0.95 -> 0.05 over 80000 steps, replay 1.5e6, 30000 episodes,
# a test every 3000, step_mul 32 (its spec summary: 60 agent steps per episode). It reached
# ~8 beacons on average. The replay (replay=frames, one frame per transition) preallocates
# about 1.02 x 1.5e6 x 64 x 84 bytes = 7.7 GiB (15 GiB with replay_frames=false).
defaults:
  - override /env: move2beacon
  - override /agent: grid
  - override /action_space: grid
env:
  step_mul: 32
agent:
  batch_size: 32
schedule:
  start: 0.95
  end: 0.05
  decay: 80000
replay:
  capacity: 1500000
optim:
  lr: 1.0e-4
train:
  episodes: 30000
  model_save_period: 500
eval:
  every_episodes: 3000
  episodes: 50
