# The report's coarse grid: 20 x 20 cells over the playable area (CollectMineralShards, DefeatRoaches).
_target_: sc2hrl.envs.options.grid
_partial_: true
rows: 20
cols: 20
function: Move_screen   # Attack_screen on DefeatRoaches
noop: false             # true: one more action, no command (the army keeps its order)
per_unit: false         # true: the own units take turns, one command each (env.channels=[turn] shows which; env.use_feature_units=true off the batched core)
mask_own_cell: false    # no standing still: per_unit, the cell of the unit in turn is not an allowed action; else no cell holding an own unit is
mask_off_objective: false  # the army only onto cells that hold the objective (a shard, a roach; ObjectiveChannels), the rest where none is in sight
snap_to_enemy: false    # Attack_screen: a click lands on the enemy pixel nearest to its cell's centre (within a cell), not the ground beside it
retreat: false          # true: one more action (after the no-op), Move_screen retreat_length px away from the enemies
retreat_length: 8.0     # retreat: pixels from the army's centre (8 px = 3 world units at screen 64)
