# Small conv net for the compass agent: conv 16@8x8 s4, conv 32@4x4 s2, FC 256.
_target_: sc2hrl.networks.small_conv.SmallConv
channels: [16, 32]
kernels: [8, 4]
strides: [4, 2]
hidden: 256
input_scale: 1.0
