# DefeatRoaches: 9 marines vs 4 roaches, +10 per roach, -1 per marine lost; ends when all marines
# are dead (terminated) or time is up (truncated). Pair with action_space.function=Attack_screen.
defaults:
  - base_minigame
map_name: DefeatRoaches
backend: embedded
screen_size: 64
step_mul: 8
observation:
  _target_: sc2hrl.envs.observations.UnitLayer
  height: 64
  width: 64
expert:
  _target_: sc2hrl.agents.minigame_experts.FocusFireExpert
