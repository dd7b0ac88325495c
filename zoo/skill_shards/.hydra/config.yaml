env:
  _target_: sc2hrl.envs.minigame.make_minigame
  map_name: CollectMineralShards
  backend: embedded
  screen_size: 64
  minimap_size: 64
  step_mul: 8
  game_steps_per_episode: null
  use_feature_units: true
  sc2_env_class: null
  observation:
    _target_: sc2hrl.envs.objectives.ObjectiveChannels
    height: 20
    width: 20
    objective: shards
    hp_levels: 16
    army_reach: 0
  target: unclaimed_neutral
  select_step_mul: 1
  info_screen: false
  channels:
  - turn_distance
  expert:
    _target_: sc2hrl.agents.minigame_experts.NearestShardExpert
  num_envs: 64
  vector: sync
  batched: true
agent:
  _target_: sc2hrl.agents.dqn.DQNAgent.from_spec
  batch_size: 64
  learning_starts: 5000
  train_frequency: 32
  gradient_steps: 1
  target_update_period: 4000
  target_update_unit: steps
  supervised_episodes: 640
  pretrain_steps: 0
  n_step: 10
  policy:
    _target_: sc2hrl.learning.dqn.DQNPolicy
    _partial_: true
    gamma: 0.9
    loss: huber
    double_dqn: true
    grad_clip: 10.0
    margin: 0.8
    margin_weight: 1.0
network:
  _target_: sc2hrl.networks.fully_conv.FullyConv
  grid:
  - ${action_space.rows}
  - ${action_space.cols}
  channels:
  - 8
  - 16
  kernels:
  - 5
  - 3
  input_scale: 1.0
  dueling: false
  extra_actions: ${sc2hrl.sum:${oc.select:action_space.noop,0},${oc.select:action_space.retreat,0}}
optim:
  _target_: torch.optim.Adam
  _partial_: true
  lr: 0.001
  eps: 1.0e-08
  fused: true
action_space:
  _target_: sc2hrl.envs.options.grid
  _partial_: true
  rows: 20
  cols: 20
  function: Move_screen
  noop: false
  per_unit: true
  mask_own_cell: false
  mask_off_objective: false
  snap_to_enemy: false
  retreat: false
  retreat_length: 8.0
reward:
  _target_: sc2hrl.envs.rewards.sparse
  _partial_: true
replay:
  _target_: sc2hrl.learning.frame_replay.FrameReplayBuffer
  _partial_: true
  capacity: 500000
  obs_dtype: uint8
  keep_expert: false
  expert_fraction: null
schedule:
  _target_: sc2hrl.learning.schedules.ExponentialEpsilon
  start: 0.95
  end: 0.05
  decay: 60000.0
train:
  episodes: 1000000
  max_steps: 500000
  model_save_period: 640
  keep_checkpoints: 0
  save_replay: false
  progress: false
  log_every_episodes: 1
eval:
  every_episodes: 640
  episodes: 100
  num_envs: 10
  reset_options: {}
  stop_above: null
seed: 0
device: auto
num_threads: 2
engine_kernel: auto
resume: null
