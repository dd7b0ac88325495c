"""A small convolutional Q network for few actions on a screen (the compass agent)."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn


class SmallConv(nn.Module):
    """conv 16@8x8 s4, conv 32@4x4 s2 (ReLU), FC ``hidden`` (ReLU), output ``n_actions``.

    The Atari-sized front end of DQN, shrunk: at 64 x 64 input the feature map is 32 x 6 x 6.

    Args:
        in_shape: (C, H, W) (or (H, W)).
        n_actions: number of discrete actions.
        channels, kernels, strides: the convolution stack.
        hidden: width of the fully connected layer.
        input_scale: multiplies the raw input (uint8 screens arrive as floats 0..4).
    """

    def __init__(self, in_shape: Sequence[int], n_actions: int, channels: Sequence[int] = (16, 32),
                 kernels: Sequence[int] = (8, 4), strides: Sequence[int] = (4, 2), hidden: int = 256,
                 input_scale: float = 1.0):
        super().__init__()
        if len(in_shape) == 2:
            in_shape = (1, *in_shape)
        c, h, w = (int(v) for v in in_shape)
        self.in_channels = c
        if not len(channels) == len(kernels) == len(strides):
            raise ValueError("network.channels, kernels and strides must have the same length")
        layers: list[nn.Module] = []
        for out, k, s in zip(channels, kernels, strides):
            layers += [nn.Conv2d(c, int(out), int(k), stride=int(s)), nn.ReLU()]
            c = int(out)
        self.features = nn.Sequential(*layers, nn.Flatten())
        with torch.no_grad():
            try:
                flat = self.features(torch.zeros(1, self.in_channels, h, w)).shape[1]
            except RuntimeError as e:
                raise ValueError(f"network: SmallConv input {tuple(in_shape)} is too small for its kernels") from e
        self.head = nn.Sequential(nn.Linear(flat, int(hidden)), nn.ReLU(), nn.Linear(int(hidden), n_actions))
        self.input_scale = float(input_scale)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if x.dim() == 3:
            x = x.unsqueeze(1)
        return self.head(self.features(x * self.input_scale))
