"""FullyConv (SC2LE, Vinyals et al. 2017): one Q value per screen cell from resolution-keeping convs."""

from __future__ import annotations

from collections.abc import Sequence

import torch
import torch.nn.functional as F
from torch import nn


def conv_trunk(in_channels: int, channels: Sequence[int], kernels: Sequence[int]) -> tuple[nn.Sequential, int]:
    """FullyConv's resolution-keeping stack: same-padded convolutions with ReLU (odd kernels);
    returns it and its output channels. Shared with the distilled student's trunk."""
    if len(channels) != len(kernels):
        raise ValueError("network.channels and network.kernels must have the same length")
    layers: list[nn.Module] = []
    c = int(in_channels)
    for out, k in zip(channels, kernels):
        if k % 2 == 0:
            raise ValueError(f"network.kernels must be odd to keep the resolution, got {k}")
        layers += [nn.Conv2d(c, int(out), int(k), padding=int(k) // 2), nn.ReLU()]
        c = int(out)
    return nn.Sequential(*layers), c


class FullyConv(nn.Module):
    """Same-padded convolutions (resolution kept), then a 1x1 convolution: a Q map, flattened.

    The SC2LE FullyConv: 16@5x5 and 32@3x3 convolutions with ReLU and padding, so every output
    cell sees its own screen neighbourhood; a 1x1 convolution gives one Q value per cell. The
    map is resized to ``grid`` = (rows, cols) of the action space (adaptive average pooling) and
    flattened row-major, so index ``r * cols + c`` is the Q value of grid cell (r, c), the same
    order as :class:`~sc2hrl.envs.action_spaces.GridActions`.

    Args:
        in_shape: (C, H, W) of the observation (or (H, W)).
        n_actions: must equal rows * cols.
        grid: (rows, cols) of the action grid; None means the input's (H, W).
        channels, kernels: the convolution stack (SC2LE: [16, 32], [5, 3]).
        input_scale: multiplies the raw input (uint8 screens arrive as floats 0..4).
        dueling: the dueling head (Wang et al. 2016): the 1x1 convolution gives the advantage map
            A(s, cell), a linear layer on the globally averaged features the state value V(s), and
            Q = V + A - mean over cells of A (the map's mean carries no action preference).
        extra_actions: Q values of actions that are no cell (a grid's no-op), after the map's:
            a linear layer on the globally averaged features (``n_actions = rows * cols + extra``).
    """

    def __init__(self, in_shape: Sequence[int], n_actions: int, grid: Sequence[int] | None = None,
                 channels: Sequence[int] = (16, 32), kernels: Sequence[int] = (5, 3), input_scale: float = 1.0,
                 dueling: bool = False, extra_actions: int = 0):
        super().__init__()
        if len(in_shape) == 2:
            in_shape = (1, *in_shape)
        c, h, w = (int(v) for v in in_shape)
        self.grid = tuple(int(g) for g in grid) if grid is not None else (h, w)
        extra = int(extra_actions)
        if extra < 0:
            raise ValueError(f"network.extra_actions must be >= 0, got {extra}")
        if len(self.grid) != 2 or self.grid[0] * self.grid[1] + extra != n_actions:
            raise ValueError(f"network.grid {list(self.grid)} has {self.grid[0] * self.grid[1]} cells"
                             + (f" and {extra} extra actions" if extra else "") + f" but the action space has "
                             f"{n_actions} actions; set network.grid=[rows,cols] of the action space"
                             + " (and network.extra_actions to its actions that are no cell)")
        self.features, c = conv_trunk(c, channels, kernels)
        self.q = nn.Conv2d(c, 1, 1)
        self.extra = nn.Linear(c, extra) if extra else None
        self.value = nn.Linear(c, 1) if dueling else None
        self.in_channels = int(in_shape[0])
        self.input_scale = float(input_scale)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if x.dim() == 3:
            x = x.unsqueeze(1)
        features = self.features(x * self.input_scale)
        q = self.q(features)
        if q.shape[-2:] != self.grid:
            q = F.adaptive_avg_pool2d(q, self.grid)
        q = q.flatten(1)
        pooled = features.mean(dim=(2, 3)) if self.extra is not None or self.value is not None else None
        if self.extra is not None:
            q = torch.cat([q, self.extra(pooled)], dim=1)
        if self.value is not None:  # advantages centred per state, plus the state's value
            q = self.value(pooled) + q - q.mean(dim=1, keepdim=True)
        return q
