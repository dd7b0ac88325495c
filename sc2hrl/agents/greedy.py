"""A frozen agent over any Q function (a distilled head, a loaded network): an :class:`Actor`
for the rollout loop, greedy or (for collecting a teacher's states) epsilon-greedy."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch

from sc2hrl.agents.base import epsilon_greedy


class GreedyAgent:
    """``argmax_a q_values(obs)[a]``, a uniform action with probability ``epsilon``; never learns.

    Args:
        q_values: ``obs batch (float tensor) -> Q (batch, n_actions)``.
        device: where the observations go.
        epsilon: exploration probability (0: greedy).
        n_actions: size of the action space (needed with ``epsilon > 0``).
        seed: seed of the exploration rng.
    """

    needs_infos = False
    learning = False

    def __init__(self, q_values: Callable[[torch.Tensor], torch.Tensor], device: str | torch.device = "cpu",
                 epsilon: float = 0.0, n_actions: int | None = None, seed: int = 0):
        if epsilon > 0 and n_actions is None:
            raise ValueError("GreedyAgent: epsilon > 0 needs n_actions")
        self.q_values = q_values
        self.n_actions = n_actions
        self.device = torch.device(device)
        self.epsilon = float(epsilon)
        self.rng = np.random.default_rng(seed)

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
        return epsilon_greedy(self.rng, self.greedy, np.asarray(obs), self.epsilon, self.n_actions or 0)


class TestEpsilon:
    """Any :class:`~sc2hrl.agents.base.Actor` in testing mode, with a uniform action instead of its own
    with probability ``epsilon`` per row (``evaluate.py epsilon=0.05``: the DQN Atari protocol's test
    epsilon, Mnih et al. 2015, which breaks the endless loops a deterministic greedy policy can fall
    into). The wrapped actor still sees every observation (agents that keep per-stream state)."""

    def __init__(self, actor, epsilon: float, n_actions: int, seed: int = 0):
        if not 0.0 <= float(epsilon) <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {epsilon}")
        self.actor, self.epsilon, self.n_actions = actor, float(epsilon), int(n_actions)
        self.rng = np.random.default_rng([int(seed), 7])

    learning = False

    @property
    def needs_infos(self) -> bool:
        return self.actor.needs_infos

    def train(self) -> TestEpsilon:
        raise RuntimeError("TestEpsilon is for testing: it never learns")

    def eval(self) -> TestEpsilon:
        self.actor.eval()
        return self

    def reset_streams(self, streams) -> None:
        self.actor.reset_streams(streams)

    def act_batch(self, obs, infos=None, streams=None) -> np.ndarray:
        own = np.asarray(self.actor.act_batch(obs, infos, streams=streams))
        return epsilon_greedy(self.rng, lambda _: own, np.asarray(obs), self.epsilon, self.n_actions)
