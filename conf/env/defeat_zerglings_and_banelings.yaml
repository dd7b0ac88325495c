# DefeatZerglingsAndBanelings (SC2LE minigame, from its map script: sc2hrl/engine/maps/defeat_zerglings_and_banelings.py, docs/engine.md).
# Defaults (backend embedded, screen_size 64, step_mul 8, observation UnitLayer 64 x 64, ...):
# sc2hrl/envs/minigame_schema.py, the one place.
defaults:
  - base_minigame
map_name: DefeatZerglingsAndBanelings
