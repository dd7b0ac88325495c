"""The DQN base agent: observations to tensors, epsilon-greedy acting, counters, modes."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch

from sc2hrl.learning.dqn import DQNPolicy
from sc2hrl.learning.nstep import NStepAccumulator

Expert = Callable[[Any, dict], int]


class DQNAgent:
    """Acts epsilon-greedily over a :class:`DQNPolicy` and feeds it transitions.

    Learning mode explores and optimises; testing mode (:meth:`eval`) acts greedily and never
    touches the optimiser or the replay. During the first ``supervised_episodes`` learning
    episodes a scripted ``expert(obs, info) -> action`` acts instead, filling the replay with
    useful transitions (the report's "supervised" mode).

    Args:
        policy: the policy module that owns networks, optimiser and replay.
        n_actions: size of the discrete action space.
        epsilon: exploration schedule over the total number of steps taken.
        batch_size: mini-batch size of each gradient step.
        learning_starts: env steps before the first gradient step.
        train_frequency: env steps between updates; ``gradient_steps`` per update.
        target_update_period: copy the target every this many ``target_update_unit``
            (``episodes`` as in the report, or ``steps``).
        n_step: store n-step transitions (``gamma**k`` targets); 1 is plain DQN.
        num_envs: env streams the n-step accumulator keeps apart.
    """

    def __init__(self, policy: DQNPolicy, n_actions: int, epsilon: Callable[[int], float], batch_size: int = 32,
                 learning_starts: int = 1000, train_frequency: int = 1, gradient_steps: int = 1,
                 target_update_period: int = 5, target_update_unit: str = "episodes",
                 device: str | torch.device = "cpu", seed: int = 0, expert: Expert | None = None,
                 supervised_episodes: int = 0, n_step: int = 1, num_envs: int = 1):
        if target_update_unit not in ("episodes", "steps"):
            raise ValueError(f"agent.target_update_unit must be 'episodes' or 'steps', got {target_update_unit!r}")
        if supervised_episodes > 0 and expert is None:
            raise ValueError("agent.supervised_episodes > 0 needs a scripted expert for this env (env.expert)")
        self.policy = policy
        self.n_actions = int(n_actions)
        self.epsilon = epsilon
        self.batch_size = int(batch_size)
        self.learning_starts = int(learning_starts)
        self.train_frequency = int(train_frequency)
        self.gradient_steps = int(gradient_steps)
        self.target_update_period = int(target_update_period)
        self.target_update_unit = target_update_unit
        self.device = torch.device(device)
        self.expert = expert
        self.supervised_episodes = int(supervised_episodes)
        self.nstep = NStepAccumulator(n_step, policy.gamma, num_envs) if n_step > 1 else None
        self.rng = np.random.default_rng(seed)
        self.learning = True
        self.steps = 0
        self.episodes = 0
        self._loss_sum = torch.zeros((), device=self.device)
        self._q_sum = torch.zeros((), device=self.device)
        self._n_losses = 0

    # -- modes ---------------------------------------------------------------------------
    def train(self) -> DQNAgent:
        """Learning mode: explore, store, optimise."""
        self.learning = True
        self.policy.network.train()
        return self

    def eval(self) -> DQNAgent:
        """Testing mode: greedy, no updates (dropout off)."""
        self.learning = False
        self.policy.network.eval()
        return self

    # -- acting --------------------------------------------------------------------------
    def to_tensor(self, obs) -> torch.Tensor:
        """One observation (or a stacked batch) as a float32 batch tensor on the agent's device."""
        t = torch.as_tensor(np.asarray(obs), device=self.device).float()
        return t.unsqueeze(0) if t.dim() == len(self.policy.replay.obs_shape) else t

    @torch.inference_mode()
    def greedy(self, obs) -> np.ndarray:
        """Greedy actions for a batch of observations."""
        return self.policy(self.to_tensor(obs)).argmax(dim=1).cpu().numpy()

    @property
    def current_epsilon(self) -> float:
        return self.epsilon(self.steps) if self.learning else 0.0

    @property
    def supervised(self) -> bool:
        """True while the scripted expert acts (first ``supervised_episodes`` learning episodes)."""
        return self.learning and self.episodes < self.supervised_episodes

    def act(self, obs, info: dict | None = None) -> int:
        """One action for one observation (see :meth:`act_batch`)."""
        return int(self.act_batch(np.asarray(obs)[None], [info or {}])[0])

    needs_infos = False  # the loops pass step infos to act_batch only when asked (or supervised)

    def reset_streams(self, streams) -> None:
        """New episodes begin in these env streams (a flat agent keeps no per-stream state)."""

    def pop_extra_stats(self) -> dict[str, float]:
        """Agent-specific scalars to log per episode (none for the flat DQN)."""
        return {}

    def act_batch(self, obs, infos: list[dict] | None = None, streams=None) -> np.ndarray:
        """Actions for a batch of observations (one per env): the expert's during supervised
        episodes, else epsilon-greedy with one batched forward pass. ``streams`` (which env each
        row is) matters only to agents with per-env state."""
        n = len(obs)
        if self.supervised:
            infos = infos or [{}] * n
            return np.array([self.expert(o, i) for o, i in zip(obs, infos)], dtype=np.int64)
        if not self.learning:
            return self.greedy(obs)
        explore = self.rng.random(n) < self.epsilon(self.steps)
        randoms = self.rng.integers(self.n_actions, size=n)
        if explore.all():  # no forward pass needed
            return randoms
        return np.where(explore, randoms, self.greedy(obs))

    # -- learning ------------------------------------------------------------------------
    def observe(self, obs, action: int, reward: float, next_obs, terminated: bool) -> None:
        """Store one transition (see :meth:`observe_batch`)."""
        self.observe_batch(np.asarray(obs)[None], [action], [reward], np.asarray(next_obs)[None], [terminated])

    def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated=None) -> None:
        """Store one transition per env, count the steps and optimise on schedule.

        ``train_frequency`` and the step-unit target period count env steps over all envs: with
        ``n`` envs one call covers ``n`` steps and runs the updates of every multiple it crosses.
        With ``n_step > 1`` the transitions go through the n-step accumulator first (it needs
        ``truncated`` to flush episode tails).
        """
        if not self.learning:
            return
        if self.nstep is None:
            self.policy.replay.add_batch(obs, actions, rewards, next_obs, terminated)
        else:
            truncated = np.zeros(len(actions), bool) if truncated is None else truncated
            for i in range(len(actions)):
                for tr in self.nstep.push(i, obs[i], actions[i], rewards[i], next_obs[i], terminated[i], truncated[i]):
                    self.policy.store(tr.obs, tr.action, tr.reward, tr.next_obs, tr.terminated, tr.k, stream=i)
        self.advance(len(actions))

    def advance(self, n: int) -> None:
        """Count ``n`` env steps; run the gradient steps and step-unit target copies they cross."""
        before = self.steps
        self.steps += int(n)
        if self.steps >= self.learning_starts and len(self.policy.replay) > 0:
            first = max(before, self.learning_starts - 1)
            n_updates = (self.steps // self.train_frequency - first // self.train_frequency) * self.gradient_steps
            if n_updates > 0:  # no target copy falls between these steps: they go as one burst
                loss_sum, q_sum = self.policy.optimise_many(n_updates, self.batch_size)
                self._loss_sum += loss_sum
                self._q_sum += q_sum
                self._n_losses += n_updates
        period = self.target_update_period
        if self.target_update_unit == "steps" and self.steps // period > before // period:
            self.policy.update_target()

    def end_episode(self) -> None:
        """Count a finished learning episode; copy the target network on the report's schedule."""
        if not self.learning:
            return
        self.episodes += 1
        if self.target_update_unit == "episodes" and self.episodes % self.target_update_period == 0:
            self.policy.update_target()

    def pop_stats(self) -> tuple[float, float]:
        """Mean loss and mean Q since the last call (NaN if no update happened); one host sync."""
        if self._n_losses == 0:
            return float("nan"), float("nan")
        loss = (self._loss_sum / self._n_losses).item()
        q = (self._q_sum / self._n_losses).item()
        self._loss_sum.zero_()
        self._q_sum.zero_()
        self._n_losses = 0
        return loss, q

    # -- state ---------------------------------------------------------------------------
    def get_state(self, with_replay: bool = False) -> dict:
        """Counters, exploration rng and the policy module's state: one checkpoint dict."""
        return {"steps": self.steps, "episodes": self.episodes, "rng": self.rng.bit_generator.state,
                "policy": self.policy.get_state(with_replay)}

    def set_state(self, state: dict) -> None:
        self.steps = int(state["steps"])
        self.episodes = int(state["episodes"])
        self.rng.bit_generator.state = state["rng"]
        self.policy.set_state(state["policy"])
