# MoveToBeacon: one marine, +1 per beacon reached (FACTS section 2). Backend: the embedded engine
# (env.backend=sc2 runs the real game). Observation: the report's single player_relative layer of
# the playable area, 64 x 64.
# Defaults (backend embedded, screen_size 64, step_mul 8, observation UnitLayer 64 x 64, ...):
# sc2hrl/envs/minigame_schema.py, the one place.
defaults:
  - base_minigame
map_name: MoveToBeacon
expert:
  _target_: sc2hrl.agents.minigame_experts.MoveToBeaconExpert
