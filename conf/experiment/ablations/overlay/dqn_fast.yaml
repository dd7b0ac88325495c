# @package _global_
# The speed settings of the DQN grid agents (aim: >= 1,000 env steps/s with learning included
# on 2 cores): an overlay listed after a best_grid_* experiment (experiment=ablations/dqn_fast_m2b|cms|dr),
# not an experiment alone. 64 worlds in the batched engine core, a narrow FullyConv ([8, 16]:
# 21 ms per Double-DQN update of batch 64 against 65 ms at [16, 32], one thread), one gradient
# step of batch 64 every 32 env steps over all worlds (a replay ratio of 2 samples per env step;
# the DQN literature's 32 / 4 = 8, best_grid_* 64 / 2 = 32), 2 torch threads, the exploration
# and target period stretched to the larger budget.
env:
  num_envs: 64
  batched: true
network:
  channels: [8, 16]
agent:
  batch_size: 64
  train_frequency: 32        # env steps over all 64 worlds per update
  learning_starts: 5000
  target_update_period: 4000  # env steps
schedule:
  decay: 60000               # e^-1 of the way from start to end at 60k env steps
replay:
  capacity: 200000
num_threads: 2
train:
  episodes: 1000000
  max_steps: 1000000
  model_save_period: 640
eval:
  every_episodes: 640        # every 153,600 env steps
  episodes: 20
  num_envs: 10
