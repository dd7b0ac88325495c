env:
  id: CartPole-v1
  kwargs: {}
  max_episode_steps: null
  num_envs: 4
  expert: null
agent:
  _target_: sc2hrl.agents.ppo.PPOAgent.from_spec
  rollout_steps: 128
  epochs: 4
  minibatches: 4
  gamma: 0.99
  gae_lambda: 0.95
  clip: 0.2
  value_coef: 0.5
  entropy_coef: 0.01
  max_grad_norm: 0.5
  clip_value: true
  normalize_advantages: true
  anneal_steps: 500000
  sample_in_eval: false
network:
  _target_: sc2hrl.networks.actor_critic.ActorCritic
  kind: mlp
  hidden:
  - 64
  - 64
  activation: tanh
  channels:
  - 16
  - 32
  kernels:
  - 5
  - 3
  grid: null
  input_scale: 1.0
  shared: false
optim:
  _target_: torch.optim.Adam
  _partial_: true
  lr: 0.00025
  eps: 1.0e-05
  fused: true
action_space:
  _target_: sc2hrl.envs.parts.identity
  _partial_: true
reward:
  _target_: sc2hrl.envs.parts.identity
  _partial_: true
replay: null
schedule: null
train:
  episodes: 1000000
  max_steps: 500000
  model_save_period: 500
  keep_checkpoints: 0
  save_replay: false
  progress: false
  log_every_episodes: 1
eval:
  every_episodes: 250
  episodes: 20
  num_envs: 4
  reset_options: {}
  stop_above: null
seed: 0
device: auto
num_threads: 1
engine_kernel: auto
resume: null
