"""Multi-layer perceptron for vector observations (the toy problems)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import torch
import torch.nn.functional as F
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
    """``obs (batch, *in_shape) -> Q (batch, n_actions)`` through ``hidden`` fully connected layers.

    With ReLU the forward pass calls the layers' functions directly (``F.linear``, ``relu``)
    instead of going through ``nn.Sequential``: the same ops, so the same numbers, without seven
    module calls per pass, which on a CartPole-sized net cost as much as the arithmetic of acting
    on one observation (``benchmarks/update_step.py``). Forward hooks on the inner layers turn
    that off (the Sequential runs, so the hooks fire)."""

    def __init__(self, in_shape: Sequence[int], n_actions: int, hidden: Sequence[int] = (128, 128),
                 activation: str = "relu"):
        super().__init__()
        trunk, width = mlp_trunk(in_shape, hidden, activation)
        self.net = nn.Sequential(*trunk, nn.Linear(width, n_actions))  # one Sequential: checkpoint keys net.N
        self.activation = activation
        self._numpy_views: tuple | None = None  # numpy_q's parameter views and what they depend on
        self._layout: tuple | None = None  # (the Sequential's modules, their hook dicts, its Linears)

    def relu_linears(self) -> list[nn.Linear] | None:
        """The Linear layers, input first, when the net is Flatten, (Linear, ReLU)*, Linear with no
        hooks on its layers (the layout the fast paths of ``forward`` and the DQN step know), else
        None."""
        if self.activation != "relu":
            return None
        modules = tuple(self.net._modules.values())
        if self._layout is None or self._layout[0] != modules:  # the hook dicts are mutated in place: keep them
            self._layout = (modules, [d for m in modules for d in (m._forward_hooks, m._forward_pre_hooks,
                                                                   m._backward_hooks)],
                            [m for m in modules if isinstance(m, nn.Linear)])
        if any(self._layout[1]):
            return None
        return list(self._layout[2])

    def numpy_q(self, x: np.ndarray) -> np.ndarray | None:
        """``forward`` on a float32 numpy batch with numpy's own matrix products, on arrays that
        share the parameters' memory (so they follow every optimiser step), or None where that
        does not apply (not a hook-free ReLU MLP, or parameters not float32 on the CPU).

        On a CartPole-sized net it takes an env step of the loop from ~249 us to ~156 us
        (``benchmarks/update_step.py``, torch greedy against this). The two BLAS libraries may round the
        last bit differently, so an exact tie between two actions can break the other way."""
        views = self._numpy_views
        # the cached views while nothing changed: the same layers, no hook, parameters where they were
        if (views is None or self._forward_hooks or self._forward_pre_hooks or self.activation != "relu"
                or tuple(self.net._modules.values()) != views[0] or any(views[1])
                or not all(slots[name] is t for slots, name, t in views[2])
                or [t.data_ptr() for _, _, t in views[2]] != views[3]):
            views = self._numpy_bind()
            if views is None:
                return None
        layers = views[4]
        one = len(x) == 1  # one observation (acting in one env): matrix-vector products, about half the time
        h = x.reshape(-1) if one else x.reshape(len(x), -1)
        last = len(layers) - 1
        for i, (w, b) in enumerate(layers):
            h = w @ h if one else h @ w.T
            h += b
            if i < last:
                np.maximum(h, 0.0, out=h)
        return h[None] if one else h

    def _numpy_bind(self) -> tuple | None:
        """``numpy_q``'s views of the parameters (None where it does not apply), with what they depend
        on: (the Sequential's modules, their hook dicts, each parameter's (slot dict, name, tensor), their
        data pointers, the [(weight, bias) arrays])."""
        self._numpy_views = None
        linears = self.relu_linears()
        if linears is None or self._forward_hooks or self._forward_pre_hooks:
            return None
        params = [t for lin in linears for t in (lin.weight, lin.bias)]
        if any(t.device.type != "cpu" or t.dtype != torch.float32 for t in params):
            return None
        arrays = [t.detach().numpy() for t in params]
        slots = [(lin._parameters, name, lin._parameters[name]) for lin in linears for name in ("weight", "bias")]
        self._numpy_views = (self._layout[0], self._layout[1], slots, [t.data_ptr() for t in params],
                             list(zip(arrays[::2], arrays[1::2])))
        return self._numpy_views

    def forward(self, x):
        linears = self.relu_linears()
        if linears is None:
            return self.net(x)
        x = x.flatten(1)
        for lin in linears[:-1]:
            x = torch.relu(F.linear(x, lin.weight, lin.bias))
        last = linears[-1]
        return F.linear(x, last.weight, last.bias)
