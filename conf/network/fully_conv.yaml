# SC2LE FullyConv: resolution-keeping convs, a 1x1 conv gives one Q value per grid cell.
# in_shape and n_actions come from the env; grid must be the action space's [rows, cols]
# (null: the observation's H x W).
_target_: sc2hrl.networks.fully_conv.FullyConv
grid: null
channels: [16, 32]
kernels: [5, 3]
input_scale: 1.0
dueling: false    # the dueling head: Q = V(s) + A(s, cell) - mean A (Wang et al. 2016)
extra_actions: 0  # Q values of actions that are no grid cell (agent=grid sets it to action_space.noop)
