# DefeatRoaches: 9 marines vs 4 roaches, +10 per roach, -1 per marine lost; ends when all marines
# are dead (terminated) or time is up (truncated). Pair with action_space.function=Attack_screen.
# Defaults (backend embedded, screen_size 64, step_mul 8, observation UnitLayer 64 x 64, ...):
# sc2hrl/envs/minigame_schema.py, the one place.
defaults:
  - base_minigame
map_name: DefeatRoaches
expert:
  _target_: sc2hrl.agents.minigame_experts.FocusFireExpert
