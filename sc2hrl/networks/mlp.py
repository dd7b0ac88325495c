"""Multi-layer perceptron for vector observations (the toy problems)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from torch import nn

ACTIVATIONS = {"relu": nn.ReLU, "tanh": nn.Tanh, "elu": nn.ELU}


def mlp_trunk(in_shape: Sequence[int], hidden: Sequence[int], activation: str = "relu") -> tuple[nn.Sequential, int]:
    """Flatten, then ``hidden`` fully connected layers with ``activation``; returns it and its
    output width. Shared with the distilled student's trunk."""
    if activation not in ACTIVATIONS:
        raise ValueError(f"network.activation: unknown {activation!r}, choose one of {sorted(ACTIVATIONS)}")
    layers: list[nn.Module] = [nn.Flatten()]
    width = math.prod(int(v) for v in in_shape)
    for h in hidden:
        layers += [nn.Linear(width, int(h)), ACTIVATIONS[activation]()]
        width = int(h)
    return nn.Sequential(*layers), width


class MLP(nn.Module):
    """``obs (batch, *in_shape) -> Q (batch, n_actions)`` through ``hidden`` fully connected layers."""

    def __init__(self, in_shape: Sequence[int], n_actions: int, hidden: Sequence[int] = (128, 128),
                 activation: str = "relu"):
        super().__init__()
        trunk, width = mlp_trunk(in_shape, hidden, activation)
        self.net = nn.Sequential(*trunk, nn.Linear(width, n_actions))  # one Sequential: checkpoint keys net.N

    def forward(self, x):
        return self.net(x)
