"""Multi-layer perceptron for vector observations (the toy problems)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from torch import nn

ACTIVATIONS = {"relu": nn.ReLU, "tanh": nn.Tanh, "elu": nn.ELU}


class MLP(nn.Module):
    """``obs (batch, *in_shape) -> Q (batch, n_actions)`` through ``hidden`` fully connected layers."""

    def __init__(self, in_shape: Sequence[int], n_actions: int, hidden: Sequence[int] = (128, 128),
                 activation: str = "relu"):
        super().__init__()
        if activation not in ACTIVATIONS:
            raise ValueError(f"network.activation: unknown {activation!r}, choose one of {sorted(ACTIVATIONS)}")
        layers: list[nn.Module] = [nn.Flatten()]
        width = math.prod(in_shape)
        for h in hidden:
            layers += [nn.Linear(width, int(h)), ACTIVATIONS[activation]()]
            width = int(h)
        layers.append(nn.Linear(width, n_actions))
        self.net = nn.Sequential(*layers)

    def forward(self, x):
        return self.net(x)
