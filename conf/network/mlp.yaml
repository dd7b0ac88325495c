# in_shape and n_actions are passed at build time from the env's spaces.
_target_: sc2hrl.networks.MLP
hidden: [128, 128]
activation: relu
