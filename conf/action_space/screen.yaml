# Every playable pixel is one action (42 x 58 = 2436 at screen 64; network.grid=[42,58]).
_target_: sc2hrl.envs.options.screen
_partial_: true
function: Move_screen
per_unit: false         # true: the own units take turns, one command each (env.channels=[turn] shows which; env.use_feature_units=true off the batched core)
mask_own_cell: false    # no standing still: per_unit, the cell of the unit in turn is not an allowed action; else no cell holding an own unit is
mask_off_objective: false  # the army only onto cells that hold the objective (a shard, a roach; ObjectiveChannels), the rest where none is in sight
