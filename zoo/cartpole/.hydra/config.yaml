env:
  id: sc2hrl/ToyCartPole-v0
  kwargs: {}
  max_episode_steps: null
  num_envs: 1
  expert:
    _target_: sc2hrl.agents.experts.CartPoleExpert
agent:
  _target_: sc2hrl.agents.dqn.DQNAgent.from_spec
  batch_size: 64
  learning_starts: 1000
  train_frequency: 1
  gradient_steps: 1
  target_update_period: 500
  target_update_unit: steps
  supervised_episodes: 0
  pretrain_steps: 0
  n_step: 1
  policy:
    _target_: sc2hrl.learning.dqn.DQNPolicy
    _partial_: true
    gamma: 0.99
    loss: huber
    double_dqn: true
    grad_clip: 10.0
    margin: 0.0
    margin_weight: 1.0
network:
  _target_: sc2hrl.networks.MLP
  hidden:
  - 128
  - 128
  activation: relu
optim:
  _target_: torch.optim.Adam
  _partial_: true
  lr: 0.0005
  eps: 1.0e-08
  fused: true
action_space:
  _target_: sc2hrl.envs.parts.identity
  _partial_: true
reward:
  _target_: sc2hrl.envs.parts.identity
  _partial_: true
replay:
  _target_: sc2hrl.learning.replay.ReplayBuffer
  _partial_: true
  capacity: 100000
  obs_dtype: float32
  keep_expert: false
  expert_fraction: null
schedule:
  _target_: sc2hrl.learning.schedules.ExponentialEpsilon
  start: 1.0
  end: 0.01
  decay: 5000.0
train:
  episodes: 1000
  max_steps: 100000
  model_save_period: 50
  keep_checkpoints: 0
  save_replay: false
  progress: false
  log_every_episodes: 1
eval:
  every_episodes: 5
  episodes: 20
  num_envs: 8
  reset_options: {}
  stop_above: 1500.0
seed: 0
device: auto
num_threads: 1
engine_kernel: auto
resume: null
