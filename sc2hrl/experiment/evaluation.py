"""Greedy test episodes of an agent on a pool of envs, one batched forward pass per step."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np


@dataclass
class EvalResult:
    returns: np.ndarray
    lengths: np.ndarray
    scores: np.ndarray  # the game's own score where the env reports info["score"], else the return

    @property
    def mean(self) -> float:
        return float(self.returns.mean())

    @property
    def std(self) -> float:
        return float(self.returns.std())


def evaluate(agent, make_env: Callable[[], gym.Env], episodes: int, num_envs: int = 8,
             seed: int = 0, reset_options: dict | None = None, progress=None) -> EvalResult:
    """Run ``episodes`` greedy episodes of ``agent`` (a DQN or HDRLN agent) in testing mode (no
    updates, no replay writes).

    Episode ``i`` is reset with seed ``seed + i``, so results do not depend on ``num_envs``.
    """
    was_learning = agent.learning
    agent.eval()
    envs = [make_env() for _ in range(min(num_envs, episodes))]
    returns, lengths, scores = np.zeros(episodes), np.zeros(episodes, dtype=np.int64), np.zeros(episodes)
    slot_episode = [-1] * len(envs)
    obs, infos = [None] * len(envs), [{}] * len(envs)
    started = 0

    def start(j: int) -> None:
        nonlocal started
        slot_episode[j] = started
        obs[j], infos[j] = envs[j].reset(seed=seed + started, options=reset_options or None)
        agent.reset_streams([j])
        started += 1

    try:
        for j in range(len(envs)):
            start(j)
        while any(e >= 0 for e in slot_episode):
            active = [j for j, e in enumerate(slot_episode) if e >= 0]
            actions = agent.act_batch(np.stack([obs[j] for j in active]),
                                      [infos[j] for j in active] if agent.needs_infos else None, streams=active)
            for j, a in zip(active, actions):
                o, r, term, trunc, info = envs[j].step(int(a))
                infos[j] = info
                i = slot_episode[j]
                returns[i] += r
                scores[i] += info.get("score", r)
                lengths[i] += 1
                obs[j] = o
                if term or trunc:
                    if progress is not None:
                        progress.update(1)
                    if started < episodes:
                        start(j)
                    else:
                        slot_episode[j] = -1
    finally:
        for env in envs:
            env.close()
        if was_learning:
            agent.train()
    return EvalResult(returns, lengths, scores)
