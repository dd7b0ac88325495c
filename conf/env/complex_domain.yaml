# The report's complex domain (embedded engine only): beacon, shards and roaches in three of four
# areas; the target is the nearest objective. Multi-channel observation (self/ally/neutral/enemy,
# selected, HP). Pair with action_space.function=Attack_screen so that the army fights on the way.
# Defaults (backend embedded, screen_size 64, step_mul 8, observation UnitLayer 64 x 64, ...):
# sc2hrl/envs/minigame_schema.py, the one place.
defaults:
  - base_minigame
map_name: ComplexDomain
observation:
  _target_: sc2hrl.envs.observations.UnitChannels
  height: 64
  width: 64
  hp_levels: 4
expert:
  _target_: sc2hrl.agents.minigame_experts.NearestObjectiveExpert
