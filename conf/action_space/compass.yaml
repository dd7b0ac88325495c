# The report's compass agent: 4 moves (up, right, down, left) of `length` screen pixels from the
# army's centre, clamped to the playable area. select_army is issued first when needed.
_target_: sc2hrl.envs.options.compass
_partial_: true
length: 8              # pixels (8 px = 3 world units at screen 64)
function: Move_screen
directions: 4          # 4 (the report's) or 8 (adds the diagonals, same length)
per_unit: false        # true: the own units take turns, each move from the unit in turn (env.channels=[turn] shows which)
mask_own_cell: false    # per_unit: the cell of the unit in turn is not an allowed action (no standing still)
