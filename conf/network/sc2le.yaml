# SC2LE's FullyConv agent over action_space=pysc2 (sc2hrl.networks.sc2le.SC2LEFullyConv): per stream
# (screen, minimap) a 1x1 embedding and 16 5x5 + 32 3x3 convolutions; spatial arguments from a 1x1
# convolution of the state; value, function and non-spatial arguments from 256 units over the state,
# average-pooled by fc_pool first (1: SC2LE's flattened state, far slower on a CPU).
_target_: sc2hrl.networks.sc2le.SC2LEFullyConv
embed: 8
channels: [16, 32]
kernels: [5, 3]
fc: 256
fc_pool: 2
