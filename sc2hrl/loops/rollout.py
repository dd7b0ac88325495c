"""The one rollout loop: test episodes of an :class:`~sc2hrl.agents.base.Actor` on a pool of envs,
one batched forward pass per step. Evaluation, GIF export and distillation's state collection
all go through :func:`rollout`; :func:`rollout_vector` plays one episode in each world of a
vector env (the batched engine core: distillation's tests, `evaluate.py batched=true`)."""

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
    interrupted: bool = False  # ``should_stop`` ended the rollout: the finished episodes only
    ids: np.ndarray | None = None  # their episode indices (None: 0, 1, ...)

    @property
    def mean(self) -> float:
        return float(self.returns.mean())

    @property
    def std(self) -> float:
        return float(self.returns.std())

def rollout(actor: Actor, make_env: Callable[[], gym.Env], episodes: int, num_envs: int = 8, seed: int = 0,
            reset_options: dict | None = None, progress=None, observer: Observer | None = None,
            should_stop: Callable[[], bool] | None = None) -> EvalResult:
    """Run ``episodes`` episodes of ``actor`` in testing mode (no updates, no replay writes).

    Episode ``i`` is reset with seed ``seed + i``, so results do not depend on ``num_envs``.
    ``observer`` sees every observation (see :data:`Observer`); when it returns True the rollout
    ends and the result holds the episodes started so far (unfinished ones partly counted).
    ``should_stop`` is asked before every step (a stop signal): when it says True the rollout ends
    at once and the result holds the finished episodes only (``interrupted``, ``ids``).
    """
    if episodes < 1 or num_envs < 1:
        raise ValueError(f"a rollout needs episodes >= 1 and num_envs >= 1, got {episodes} and {num_envs}")
    was_learning = actor.learning
    actor.eval()
    pool = _Pool(actor, [make_env() for _ in range(min(num_envs, episodes))], episodes, seed, reset_options,
                 observer, progress, should_stop)
    try:
        pool.run()
    finally:
        for env in pool.envs:
            env.close()
        if was_learning:
            actor.train()
    returns, lengths, scores = np.array(pool.returns), np.array(pool.lengths, dtype=np.int64), np.array(pool.scores)
    if pool.interrupted:
        ids = np.flatnonzero(pool.finished)
        return EvalResult(returns[ids], lengths[ids], scores[ids], interrupted=True, ids=ids)
    return EvalResult(returns, lengths, scores)


class _Pool:
    """The envs of one rollout: slot ``j`` plays episode ``episode[j]`` (-1: idle)."""

    def __init__(self, actor, envs, episodes, seed, reset_options, observer, progress, should_stop=None):
        self.actor, self.envs, self.episodes, self.seed = actor, envs, episodes, seed
        self.reset_options, self.observer, self.progress = reset_options or None, observer, progress
        self.should_stop, self.interrupted = should_stop, False
        # per started episode, grown as episodes start (a huge ``episodes`` allocates nothing up front)
        self.returns: list[float] = []
        self.scores: list[float] = []
        self.lengths: list[int] = []
        self.finished: list[bool] = []
        self.episode = [-1] * len(envs)
        self.obs, self.infos = [None] * len(envs), [{}] * len(envs)
        self.started, self.stopped = 0, False

    def _observe(self, j: int, done: bool) -> None:
        if self.observer and self.observer(j, self.envs[j], self.obs[j], self.infos[j], done):
            self.stopped = True

    def start(self, j: int) -> None:
        self.episode[j] = self.started
        self.returns.append(0.0)
        self.scores.append(0.0)
        self.lengths.append(0)
        self.finished.append(False)
        self.obs[j], self.infos[j] = self.envs[j].reset(seed=self.seed + self.started, options=self.reset_options)
        self.actor.reset_streams([j])
        self.started += 1
        self._observe(j, False)

    def run(self) -> None:
        for j in range(len(self.envs)):
            self.start(j)
        while not self.stopped and any(e >= 0 for e in self.episode):
            if self.should_stop is not None and self.should_stop():
                self.stopped = self.interrupted = True
                break
            active = [j for j, e in enumerate(self.episode) if e >= 0]
            actions = self.actor.act_batch(np.stack([self.obs[j] for j in active]),
                                           [self.infos[j] for j in active] if self.actor.needs_infos else None,
                                           streams=active)
            for j, a in zip(active, actions):
                self.step(j, a if np.ndim(a) else int(a))  # a pysc2 call is a vector

    def step(self, j: int, action) -> None:
        obs, reward, terminated, truncated, info = self.envs[j].step(action)
        i = self.episode[j]
        self.returns[i] += reward
        self.scores[i] += info.get("score", reward)
        self.lengths[i] += 1
        self.obs[j], self.infos[j] = obs, info
        self._observe(j, terminated or truncated)
        if terminated or truncated:
            self.finished[i] = True
            if self.progress is not None:
                self.progress.update(1)
            if self.started < self.episodes and not self.stopped:
                self.start(j)
            else:
                self.episode[j] = -1


def split_infos(infos: dict, n: int) -> list[dict]:
    """A vector env's info dict of arrays as one dict per env (masked keys only where set)."""
    out: list[dict] = [{} for _ in range(n)]
    for key, values in infos.items():
        if key.startswith("_"):
            continue
        mask = infos.get("_" + key)
        for i in range(n):
            if mask is None or mask[i]:
                out[i][key] = values[i]
    return out


def rollout_vector(actor: Actor, envs: gym.vector.VectorEnv, seed: int = 0, progress=None) -> EvalResult:
    """One test episode in each of the ``envs.num_envs`` worlds of a vector env (reset once with
    ``seed``; a world that finished keeps stepping, its steps uncounted), so every world counts
    exactly one episode and short episodes are not over-represented."""
    was_learning = actor.learning
    actor.eval()
    n = envs.num_envs
    returns, scores, lengths = np.zeros(n), np.zeros(n), np.zeros(n, dtype=np.int64)
    try:
        obs, infos = envs.reset(seed=seed)
        actor.reset_streams(range(n))
        live = np.ones(n, bool)
        while live.any():
            actions = actor.act_batch(obs, split_infos(infos, n) if actor.needs_infos else None, streams=range(n))
            obs, reward, terminated, truncated, infos = envs.step(actions)
            returns += np.where(live, reward, 0.0)
            scores += np.where(live, infos.get("score", reward), 0.0)
            lengths += live
            ended = live & (np.asarray(terminated) | np.asarray(truncated))
            live &= ~ended
            if progress is not None and ended.any():
                progress.update(int(ended.sum()))
    finally:
        envs.close()
        if was_learning:
            actor.train()
    return EvalResult(returns, lengths, scores)
