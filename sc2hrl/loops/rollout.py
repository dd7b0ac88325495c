"""The one rollout loop: test episodes of an :class:`~sc2hrl.agents.base.Actor` on a pool of envs,
one batched forward pass per step. Evaluation, GIF export and distillation's state collection
all go through :func:`rollout`."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from sc2hrl.agents.base import Actor

# observer(slot, env, obs, info, done) after each reset (done False) and each step; True stops the rollout
Observer = Callable[[int, gym.Env, np.ndarray, dict, bool], bool | None]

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

def rollout(actor: Actor, make_env: Callable[[], gym.Env], episodes: int, num_envs: int = 8, seed: int = 0,
            reset_options: dict | None = None, progress=None, observer: Observer | None = None) -> EvalResult:
    """Run ``episodes`` episodes of ``actor`` in testing mode (no updates, no replay writes).

    Episode ``i`` is reset with seed ``seed + i``, so results do not depend on ``num_envs``.
    ``observer`` sees every observation (see :data:`Observer`); when it returns True the rollout
    ends and the result holds the episodes started so far (unfinished ones partly counted).
    """
    if episodes < 1 or num_envs < 1:
        raise ValueError(f"a rollout needs episodes >= 1 and num_envs >= 1, got {episodes} and {num_envs}")
    was_learning = actor.learning
    actor.eval()
    envs = [make_env() for _ in range(min(num_envs, episodes))]
    returns, lengths, scores = np.zeros(episodes), np.zeros(episodes, dtype=np.int64), np.zeros(episodes)
    slot_episode = [-1] * len(envs)
    obs, infos = [None] * len(envs), [{}] * len(envs)
    started, stop = 0, False

    def start(j: int) -> bool:
        nonlocal started
        slot_episode[j] = started
        obs[j], infos[j] = envs[j].reset(seed=seed + started, options=reset_options or None)
        actor.reset_streams([j])
        started += 1
        return bool(observer and observer(j, envs[j], obs[j], infos[j], False))

    try:
        for j in range(len(envs)):
            stop = start(j) or stop
        while not stop and any(e >= 0 for e in slot_episode):
            active = [j for j, e in enumerate(slot_episode) if e >= 0]
            actions = actor.act_batch(np.stack([obs[j] for j in active]),
                                      [infos[j] for j in active] if actor.needs_infos else None, streams=active)
            for j, a in zip(active, actions):
                o, r, term, trunc, info = envs[j].step(int(a))
                i = slot_episode[j]
                returns[i] += r
                scores[i] += info.get("score", r)
                lengths[i] += 1
                obs[j], infos[j] = o, info
                stop = bool(observer and observer(j, envs[j], o, info, term or trunc)) or stop
                if term or trunc:
                    if progress is not None:
                        progress.update(1)
                    if started < episodes and not stop:
                        stop = start(j) or stop
                    else:
                        slot_episode[j] = -1
    finally:
        for env in envs:
            env.close()
        if was_learning:
            actor.train()
    n = started if stop else episodes
    return EvalResult(returns[:n], lengths[:n], scores[:n])
