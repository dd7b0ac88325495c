"""A frozen greedy agent over any Q function (a distilled head, a loaded network) for the
evaluation loop: the same acting interface as the DQN agent in testing mode."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch


class GreedyAgent:
    """``argmax_a q_values(obs)[a]``; never learns."""

    needs_infos = False
    supervised = False
    learning = False

    def __init__(self, q_values: Callable[[torch.Tensor], torch.Tensor], device: str | torch.device = "cpu"):
        self.q_values = q_values
        self.device = torch.device(device)

    def train(self) -> GreedyAgent:
        return self

    def eval(self) -> GreedyAgent:
        return self

    def reset_streams(self, streams) -> None:
        """No per-stream state."""

    @torch.no_grad()
    def greedy(self, obs) -> np.ndarray:
        return self.q_values(torch.as_tensor(np.asarray(obs), device=self.device).float()).argmax(dim=1).cpu().numpy()

    def act_batch(self, obs, infos=None, streams=None) -> np.ndarray:
        return self.greedy(obs)
