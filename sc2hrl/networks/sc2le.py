"""SC2LE's FullyConv agent (Vinyals et al. 2017, section 4.3) over ``action_space=pysc2``'s observation.

``network=sc2le``. The screen and the minimap each pass an embedding (a 1x1 convolution: SC2LE embeds
the categorical layers, which arrive one-hot, the same way) and two convolutions (16 5x5 and 32 3x3
filters, stride 1, padded: the resolution stays); the state is their outputs and the broadcast
non-spatial features (log player vector) concatenated. A 1x1 convolution of the state gives each
spatial argument's logits (screen, minimap, screen2), one per pixel. The value, the function
identifier and the non-spatial arguments come from a fully connected layer of 256 units over the
flattened state; here the state is average-pooled by ``fc_pool`` first (SC2LE flattens it whole: at
a 64 x 64 state that layer alone is ~70M multiply-adds, the rest of the network ~15M). The function
logits of the functions ``available_actions`` does not allow are masked out (-1e9).

``forward`` returns ``(logits, value)``: the logits of all heads concatenated in the order of
``Interface.nvec`` (the function, then pysc2's 13 argument types); ``sc2hrl.learning.calls`` turns them
into the distribution over calls.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
import torch.nn.functional as F
from torch import nn

from sc2hrl.envs.sc2le import N_PLAYER, SPATIAL, Interface

MASKED = -1e9


def _init(layer: nn.Module, std: float) -> nn.Module:
    nn.init.orthogonal_(layer.weight, std)
    nn.init.zeros_(layer.bias)
    return layer


def _stream(c_in: int, embed: int, channels: Sequence[int], kernels: Sequence[int]) -> tuple[nn.Sequential, int]:
    layers: list[nn.Module] = [_init(nn.Conv2d(c_in, embed, 1), 1.0)]
    c = embed
    for out, k in zip(channels, kernels):
        layers += [_init(nn.Conv2d(c, out, k, padding=k // 2), math.sqrt(2)), nn.ReLU()]
        c = out
    return nn.Sequential(*layers), c


class SC2LEFullyConv(nn.Module):
    """``obs (B, C, S, S) -> (logits (B, sum(nvec)), value (B,))`` (see the module docstring).

    Args:
        in_shape, n_actions: the observation's shape and the number of functions (checked against the
            interface).
        interface: the env's :class:`~sc2hrl.envs.sc2le.Interface`.
        embed: channels of each stream's 1x1 embedding.
        channels, kernels: each stream's convolutions (SC2LE: 16 5x5, 32 3x3).
        fc: units of the fully connected layer (SC2LE: 256).
        fc_pool: average pooling of the state before it (1: none, SC2LE's).
    """

    def __init__(self, in_shape: Sequence[int], n_actions: int, interface: Interface, embed: int = 8,
                 channels: Sequence[int] = (16, 32), kernels: Sequence[int] = (5, 3), fc: int = 256, fc_pool: int = 2):
        super().__init__()
        if tuple(in_shape) != interface.shape:
            raise ValueError(f"network=sc2le: observation {list(in_shape)} is not the interface's {list(interface.shape)}")
        if n_actions != interface.n_functions:
            raise ValueError(f"network=sc2le: {n_actions} actions, the interface has {interface.n_functions} functions")
        s = interface.size
        if fc_pool < 1 or s % fc_pool:
            raise ValueError(f"network.fc_pool must divide the screen size {s}, got {fc_pool}")
        self.interface = interface
        self.screen, c1 = _stream(interface.n_screen, embed, channels, kernels)
        self.minimap, c2 = _stream(interface.n_minimap, embed, channels, kernels)
        state = c1 + c2 + N_PLAYER
        self.spatial = _init(nn.Conv2d(state, len(SPATIAL), 1), 0.01)
        self.fc_pool = int(fc_pool)
        self.fc = nn.Sequential(_init(nn.Linear(state * (s // self.fc_pool) ** 2, fc), math.sqrt(2)), nn.ReLU())
        self.value = _init(nn.Linear(fc, 1), 1.0)
        self.function = _init(nn.Linear(fc, interface.n_functions), 0.01)
        self.nonspatial_sizes = [n for name, n in zip(interface.arg_names, interface.arg_sizes) if name not in SPATIAL]
        self.nonspatial = _init(nn.Linear(fc, sum(self.nonspatial_sizes)), 0.01)
        if tuple(interface.arg_names[:len(SPATIAL)]) != SPATIAL:
            raise ValueError("pysc2's argument types must start with the spatial ones")

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        i = self.interface
        b, s = x.shape[0], i.size
        screen = self.screen(x[:, :i.n_screen])
        minimap = self.minimap(x[:, i.n_screen:i.player_plane])
        player = x[:, i.player_plane].reshape(b, s * s)[:, :N_PLAYER]
        state = torch.cat([screen, minimap, player[:, :, None, None].expand(b, N_PLAYER, s, s)], dim=1)
        spatial = self.spatial(state).flatten(2)  # (B, 3, S*S)
        pooled = F.avg_pool2d(state, self.fc_pool) if self.fc_pool > 1 else state
        hidden = self.fc(pooled.flatten(1))
        available = x[:, i.mask_plane:].reshape(b, -1)[:, :i.n_functions] > 0.5
        functions = self.function(hidden).masked_fill(~available, MASKED)
        logits = torch.cat([functions, spatial.flatten(1), self.nonspatial(hidden)], dim=1)
        return logits, self.value(hidden).squeeze(-1)
