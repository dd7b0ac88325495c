"""A multi-skill Q network: one shared trunk, one output head per skill (policy distillation).

Heads can be added at any time (:meth:`MultiHeadNet.add_head`: PyTorch builds the graph per call,
so a grown network needs no rebuild); existing heads are untouched by the addition.

Beside the skill heads the student can hold one *primitive-action head* (the 2019 report's student
has an output layer for the primitive actions beside its N skill heads): ``forward(x, PRIMITIVE)``.
The report does not say what trains it; here distillation trains it on every teacher's minibatch
(one policy over the shared primitive actions that imitates whichever teacher's state it sees, as
in Actor-Mimic's multi-task network), so it is tested in every teacher's env beside the own heads.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
import torch.nn.functional as F
from torch import nn

from sc2hrl.networks.fully_conv import conv_trunk
from sc2hrl.networks.mlp import mlp_trunk

KINDS = ("fully_conv", "mlp")
PRIMITIVE = "primitive"  # forward(x, PRIMITIVE): the primitive-action head


class _ConvHead(nn.Module):
    """1x1 convolution to one Q value per cell, pooled to the head's grid and flattened."""

    def __init__(self, channels: int, grid: Sequence[int]):
        super().__init__()
        self.q = nn.Conv2d(channels, 1, 1)
        self.grid = tuple(int(g) for g in grid)

    def forward(self, features):
        q = self.q(features)
        if q.shape[-2:] != self.grid:
            q = F.adaptive_avg_pool2d(q, self.grid)
        return q.flatten(1)


class MultiHeadNet(nn.Module):
    """``(obs, head) -> Q (batch, n_actions[head])`` through a shared trunk.

    Args:
        in_shape: (C, H, W) of the observation every head sees (an input with fewer channels is
            zero-padded at the end: the heads of whole-army teachers beside a per-unit one's).
        heads: one dict per head: ``n_actions`` and, for ``fully_conv``, ``grid`` (rows, cols;
            default the input's H x W) with ``rows * cols == n_actions``.
        kind: ``fully_conv`` (FullyConv's resolution-keeping convolutions; a 1x1 conv per head)
            or ``mlp`` (fully connected layers; a linear layer per head).
        channels, kernels: the fully_conv trunk. hidden: the mlp trunk.
        input_scale: multiplies the raw input.
        primitive: a head spec like those of ``heads`` for the primitive-action head (None: none).
    """

    def __init__(self, in_shape: Sequence[int], heads: Sequence[dict] = (), kind: str = "fully_conv",
                 channels: Sequence[int] = (16, 32), kernels: Sequence[int] = (5, 3),
                 hidden: Sequence[int] = (256,), input_scale: float = 1.0, primitive: dict | None = None):
        super().__init__()
        if kind not in KINDS:
            raise ValueError(f"network.kind: unknown {kind!r}, choose one of {list(KINDS)}")
        self.in_shape = tuple(int(v) for v in in_shape)
        self.kind = kind
        self.config = {"kind": kind, "channels": [int(c) for c in channels], "kernels": [int(k) for k in kernels],
                       "hidden": [int(h) for h in hidden], "input_scale": float(input_scale)}
        self.input_scale = float(input_scale)
        # the single nets' own trunks (FullyConv's conv stack, the MLP's layers)
        if kind == "fully_conv":
            self.trunk, self.width = conv_trunk(self.in_shape[0], channels, kernels)
        else:
            self.trunk, self.width = mlp_trunk(self.in_shape, hidden)
        self.heads = nn.ModuleList()
        self.head_specs: list[dict] = []
        for spec in heads:
            self.add_head(**spec)
        self.primitive: nn.Module | None = None
        self.primitive_spec: dict | None = None
        if primitive is not None:
            self.add_primitive_head(**primitive)

    def add_head(self, n_actions: int, grid: Sequence[int] | None = None) -> int:
        """Append a head with ``n_actions`` outputs; returns its index."""
        head, spec = self._new_head(n_actions, grid)
        self.heads.append(head)
        self.head_specs.append(spec)
        return len(self.heads) - 1

    def add_primitive_head(self, n_actions: int, grid: Sequence[int] | None = None) -> None:
        """Give the network its primitive-action head (``forward(x, PRIMITIVE)``)."""
        if self.primitive is not None:
            raise ValueError("this network already has a primitive-action head")
        self.primitive, self.primitive_spec = self._new_head(n_actions, grid)

    def _new_head(self, n_actions: int, grid: Sequence[int] | None) -> tuple[nn.Module, dict]:
        n_actions = int(n_actions)
        if self.kind == "fully_conv":
            grid = tuple(int(g) for g in grid) if grid is not None else self.in_shape[1:]
            if grid[0] * grid[1] != n_actions:
                raise ValueError(f"head grid {list(grid)} has {grid[0] * grid[1]} cells for {n_actions} actions: "
                                 "a fully_conv student needs grid (one Q value per cell) teachers")
            head: nn.Module = _ConvHead(self.width, grid)
            spec = {"n_actions": n_actions, "grid": list(grid)}
        else:
            head = nn.Linear(self.width, n_actions)
            spec = {"n_actions": n_actions, "grid": None}
        param = next(self.trunk.parameters(), None)
        return (head.to(param.device) if param is not None else head), spec

    def features(self, x: torch.Tensor) -> torch.Tensor:
        if x.dim() == len(self.in_shape):
            x = x.unsqueeze(0)
        if len(self.in_shape) == 1 and x.shape[-1] < self.in_shape[0]:
            # a shorter vector (toy problems of different observation lengths share one mlp trunk):
            # zero-padded at the end, as the student was trained
            x = torch.nn.functional.pad(x, (0, self.in_shape[0] - x.shape[-1]))
        elif len(self.in_shape) == 3 and x.shape[1] < self.in_shape[0]:
            # fewer channels (a whole-army teacher's observation beside a per-unit one's, which ends
            # with the channels of the unit in turn): zero channels at the end, as the student was trained
            x = torch.nn.functional.pad(x, (0, 0, 0, 0, 0, self.in_shape[0] - x.shape[1]))
        return self.trunk(x * self.input_scale)

    def head(self, head: int | str) -> nn.Module:
        """Head ``head`` (an index, or :data:`PRIMITIVE`), applied to :meth:`features`."""
        if head == PRIMITIVE:
            if self.primitive is None:
                raise ValueError("this student has no primitive-action head (distill.primitive_head=true)")
            return self.primitive
        return self.heads[head]

    def forward(self, x: torch.Tensor, head: int | str = 0) -> torch.Tensor:
        return self.head(head)(self.features(x))

    def spec(self) -> dict:
        """Constructor arguments that rebuild this network (heads included)."""
        return {"in_shape": list(self.in_shape), "heads": [dict(s) for s in self.head_specs],
                "primitive": None if self.primitive_spec is None else dict(self.primitive_spec), **self.config}


def count_parameters(module: nn.Module) -> int:
    """Number of parameters of a module."""
    return sum(p.numel() for p in module.parameters())
