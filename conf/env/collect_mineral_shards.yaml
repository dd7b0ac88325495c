# CollectMineralShards: two marines, +1 per shard; the target is the shard nearest to the army.
# Defaults (backend embedded, screen_size 64, step_mul 8, observation UnitLayer 64 x 64, ...):
# sc2hrl/envs/minigame_schema.py, the one place.
defaults:
  - base_minigame
map_name: CollectMineralShards
expert:
  _target_: sc2hrl.agents.minigame_experts.NearestShardExpert
