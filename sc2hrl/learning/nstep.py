"""n-step transition accumulator (one stream per env), in the manner of Dopamine's replay.

From one-step transitions it emits ``(s_t, a_t, R, s_{t+k}, terminated, k, expert)`` with
``R = sum_{i<k} gamma**i r_{t+i}`` and ``k = n``; at an episode end the remaining shorter tails
are flushed (``k < n``). A time-limit truncation is not terminal: its tails still bootstrap from
the last observation, with ``gamma**k``. ``expert`` is the mark of the first step (whether a
scripted expert chose ``a_t``: the action DQfD's margin loss imitates).
"""

from __future__ import annotations

from collections import deque
from typing import NamedTuple

import numpy as np


class Transition(NamedTuple):
    obs: np.ndarray
    action: int
    reward: float
    next_obs: np.ndarray
    terminated: bool
    k: int
    expert: bool = False


class NStepAccumulator:
    """Turns each env's stream of one-step transitions into n-step ones."""

    def __init__(self, n: int, gamma: float, num_envs: int = 1):
        if n < 1:
            raise ValueError(f"agent.n_step must be >= 1, got {n}")
        self.n, self.gamma = int(n), float(gamma)
        self.queues: list[deque] = [deque() for _ in range(num_envs)]

    def _emit(self, queue: deque, next_obs, terminated: bool) -> Transition:
        ret, discount = 0.0, 1.0
        for _, _, r, _ in queue:
            ret += discount * r
            discount *= self.gamma
        obs, action, _, expert = queue[0]
        return Transition(obs, action, ret, next_obs, terminated, len(queue), expert)

    def push(self, env: int, obs, action: int, reward: float, next_obs, terminated: bool,
             truncated: bool, expert: bool = False) -> list[Transition]:
        """Add one step of env ``env`` (``expert``: a scripted expert chose ``action``); returns the
        transitions that became complete."""
        queue = self.queues[env]
        queue.append((obs, int(action), float(reward), bool(expert)))
        out = []
        if terminated or truncated:
            while queue:
                out.append(self._emit(queue, next_obs, terminated))
                queue.popleft()
        elif len(queue) == self.n:
            out.append(self._emit(queue, next_obs, False))
            queue.popleft()
        return out

    def clear(self) -> None:
        for queue in self.queues:
            queue.clear()
