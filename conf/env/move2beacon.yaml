# MoveToBeacon: one marine, +1 per beacon reached (FACTS section 2). Backend: the embedded engine
# (env.backend=sc2 runs the real game). Observation: the report's single player_relative layer of
# the playable area, 64 x 64.
defaults:
  - base_minigame
map_name: MoveToBeacon
backend: embedded
screen_size: 64
step_mul: 8
observation:
  _target_: sc2hrl.envs.observations.UnitLayer
  height: 64
  width: 64
expert:
  _target_: sc2hrl.agents.minigame_experts.MoveToBeaconExpert
