"""The policy over pysc2 calls (SC2LE, section 4.1): ``pi(a|s) = pi(a_0|s) * prod_l pi(a_l|s)`` over the
function identifier ``a_0`` and the arguments ``a_l`` that function takes; every head is sampled
independently of the others (FullyConv's policy), and the arguments a function does not take count
neither in its log-probability nor in its entropy.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch
import torch.nn.functional as F


class CallDistribution:
    """Over the concatenated ``logits`` (B, sum(sizes)) of the heads of ``sizes`` (the function first);
    ``uses`` (n_functions, n_heads - 1): bool or float, which argument types each function takes."""

    def __init__(self, logits: torch.Tensor, sizes: Sequence[int], uses: torch.Tensor):
        self.logits = logits
        self.sizes = [int(n) for n in sizes]
        self.parts = logits.split(self.sizes, dim=1)
        self.uses = uses.to(logits.dtype)
        self._logp: list[torch.Tensor] | None = None

    @property
    def logp(self) -> list[torch.Tensor]:
        if self._logp is None:
            self._logp = [F.log_softmax(p, dim=1) for p in self.parts]
        return self._logp

    def sample(self, generator: torch.Generator | None = None) -> torch.Tensor:
        """(B, n_heads) int64: one draw of every head (Gumbel-max on one uniform draw of all logits)."""
        u = torch.rand(self.logits.shape, generator=generator, device=self.logits.device, dtype=self.logits.dtype)
        g = self.logits - torch.log(-torch.log(u.clamp_min(1e-20)))
        return torch.stack([p.argmax(dim=1) for p in g.split(self.sizes, dim=1)], dim=1)

    def mode(self) -> torch.Tensor:
        return torch.stack([p.argmax(dim=1) for p in self.parts], dim=1)

    def log_prob(self, actions: torch.Tensor) -> torch.Tensor:
        """(B,): log pi of the function plus those of the arguments it takes."""
        a = actions.long()
        heads = torch.stack([lp.gather(1, a[:, k:k + 1]).squeeze(1) for k, lp in enumerate(self.logp)], dim=1)
        used = self.uses[a[:, 0]]  # (B, n_heads - 1)
        return heads[:, 0] + (heads[:, 1:] * used).sum(dim=1)

    def entropy(self, actions: torch.Tensor) -> torch.Tensor:
        """(B,): the function head's entropy plus those of the argument heads the taken function uses."""
        h = torch.stack([-(lp.exp() * lp).sum(dim=1) for lp in self.logp], dim=1)
        used = self.uses[actions.long()[:, 0]]
        return h[:, 0] + (h[:, 1:] * used).sum(dim=1)


def call_distribution(interface) -> callable:
    """``logits -> CallDistribution`` for an :class:`~sc2hrl.envs.sc2le.Interface`."""
    uses = torch.as_tensor(np.asarray(interface.uses))
    cache: dict = {}

    def make(logits: torch.Tensor) -> CallDistribution:
        key = logits.device
        if key not in cache:
            cache[key] = uses.to(key)
        return CallDistribution(logits, interface.nvec, cache[key])

    return make
