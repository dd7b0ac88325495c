# The report's compass agent: 4 moves (up, right, down, left) of `length` screen pixels from the
# army's centre, clamped to the playable area. select_army is issued first when needed.
_target_: sc2hrl.envs.action_spaces.compass
_partial_: true
length: 8              # pixels (8 px = 3 world units at screen 64)
function: Move_screen
directions: 4          # 4 (the report's) or 8 (adds the diagonals, same length)
per_unit: false        # true: the own units take turns, each move from the unit in turn (sc2hrl.envs.per_unit)
turn_channels: mark      # per_unit: mark (one 0/1 channel, the unit in turn) or distance (closeness to it and to the others)
turn_reach: null        # distance: the cells over which the closeness falls to 0 (null: the larger side)
mask_own_cell: false    # per_unit: the cell of the unit in turn is not an allowed action (no standing still)
