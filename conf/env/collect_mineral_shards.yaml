# CollectMineralShards: two marines, +1 per shard; the target is the shard nearest to the army.
defaults:
  - base_minigame
map_name: CollectMineralShards
backend: embedded
screen_size: 64
step_mul: 8
observation:
  _target_: sc2hrl.envs.observations.UnitLayer
  height: 64
  width: 64
expert:
  _target_: sc2hrl.agents.minigame_experts.NearestShardExpert
