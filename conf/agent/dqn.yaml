# DQN with the report's toy-problem hyperparameters (FACTS: appendix), Double DQN on.
defaults:
  - base_dqn
gamma: 0.99
batch_size: 128
eps_start: 0.95
eps_end: 0.01
eps_decay: 40000
eps_schedule: exponential   # or linear (over eps_decay steps, as SB3/CleanRL)
target_update_period: 5
target_update_unit: episodes
replay_capacity: 100000
replay_dtype: float32
learning_starts: 1000
train_frequency: 1
gradient_steps: 1
loss: huber
double_dqn: true
grad_clip: 10.0
supervised_episodes: 0
