"""The DQN base agent: observations to tensors, epsilon-greedy acting, counters, modes."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import torch
from tqdm.auto import tqdm

from sc2hrl.agents.base import AgentSpec, check_diverged, epsilon_greedy
from sc2hrl.learning.dqn import DQNPolicy
from sc2hrl.learning.nstep import NStepAccumulator
from sc2hrl.learning.replay import ReplayBuffer

# Greedy actions for up to this many observations go through the network's numpy forward pass
# where it has one (MLP.numpy_q: a few microseconds of numpy instead of torch's per-op dispatch).
NUMPY_ACTING_ROWS = 8

Expert = Callable[[Any, dict], int]


class DQNAgent:
    """Acts epsilon-greedily over a :class:`DQNPolicy` and feeds it transitions.

    Learning mode explores and optimises; testing mode (:meth:`eval`) acts greedily and never
    touches the optimiser or the replay. During the first ``supervised_episodes`` learning
    episodes a scripted ``expert(obs, info) -> action`` acts instead, filling the replay with
    useful transitions (the report's "supervised" mode). With ``pretrain_steps > 0`` the end of
    that phase runs DQfD's pre-training (Hester et al. 2018): that many gradient steps on the
    replay, which then holds the demonstrations alone, before the agent's own first action.

    Args:
        policy: the policy module that owns networks, optimiser and replay.
        n_actions: size of the discrete action space.
        epsilon: exploration schedule over the total number of steps taken.
        batch_size: mini-batch size of each gradient step.
        learning_starts: env steps before the first gradient step.
        train_frequency: env steps between updates; ``gradient_steps`` per update.
        target_update_period: copy the target every this many ``target_update_unit``
            (``episodes`` as in the report, or ``steps``).
        nstep: the n-step accumulator transitions pass through before the replay (None: one-step).
        pretrain_steps: gradient steps on the demonstrations when the ``supervised_episodes``-th
            episode ends (0: none); the target is copied every ``target_update_period *
            gradient_steps / train_frequency`` of them with ``target_update_unit=steps`` (the
            ratio of updates to copies training keeps), else before and after them.
        obs_shape: shape of one observation (default: the replay's).
        action_mask: the allowed actions as a function of the observation (``obs tensor -> bool
            (batch, n_actions)``, the env's ``action_space.mask_own_cell``): greedy and random
            actions keep to them, and the policy module's TD targets maximise over them.

    Built from config by :meth:`from_spec` (``conf/agent/dqn.yaml``).
    """

    def __init__(self, policy: DQNPolicy, n_actions: int, epsilon: Callable[[int], float], batch_size: int = 32,
                 learning_starts: int = 1000, train_frequency: int = 1, gradient_steps: int = 1,
                 target_update_period: int = 5, target_update_unit: str = "episodes",
                 device: str | torch.device = "cpu", seed: int = 0, expert: Expert | None = None,
                 supervised_episodes: int = 0, nstep: NStepAccumulator | None = None,
                 obs_shape: tuple[int, ...] | None = None, action_mask: Callable | None = None,
                 pretrain_steps: int = 0):
        target_update_unit = str(getattr(target_update_unit, "value", target_update_unit))
        if target_update_unit not in ("episodes", "steps"):
            raise ValueError(f"agent.target_update_unit must be 'episodes' or 'steps', got {target_update_unit!r}")
        if supervised_episodes > 0 and expert is None:
            raise ValueError("agent.supervised_episodes > 0 needs a scripted expert for this env (env.expert)")
        if pretrain_steps < 0 or (pretrain_steps > 0 and supervised_episodes == 0):
            raise ValueError(f"agent.pretrain_steps must be >= 0 and needs agent.supervised_episodes > 0 (the "
                             f"demonstrations it trains on), got {pretrain_steps} with {supervised_episodes}")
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
        self.pretrain_steps = int(pretrain_steps)
        self.nstep = nstep
        self.obs_shape = tuple(obs_shape if obs_shape is not None else policy.replay.obs_shape)
        self.action_mask = action_mask
        if action_mask is not None:
            policy.action_mask = action_mask
        self.rng = np.random.default_rng(seed)
        self.learning = True
        self.steps = 0
        self.episodes = 0
        self._loss_sum = torch.zeros((), device=self.device)
        # the network's numpy forward pass for small CPU batches (None: always torch)
        self._numpy_q = getattr(policy.network, "numpy_q", None) if self.device.type == "cpu" else None
        self._q_sum = torch.zeros((), device=self.device)
        self._n_losses = 0
        self._stats_since = 0  # env step of the last pop_stats

    @classmethod
    def from_spec(cls, spec: AgentSpec, policy: Callable[..., DQNPolicy], epsilon: Callable[[int], float],
                  replay: Callable | None = None, n_step: int = 1, **hyperparameters) -> DQNAgent:
        """Network (``spec.network``) -> replay -> policy module -> agent, each handed to the next.

        ``policy`` and ``replay`` are partials (the ``agent.policy`` node and the ``replay`` group)
        completed here with the spec's sizes; ``replay=None`` builds an acting-only agent (no
        memory allocated; :meth:`observe_batch` then fails). ``epsilon`` is the ``schedule`` group.
        """
        if n_step < 1:
            raise ValueError(f"agent.n_step must be >= 1, got {n_step}")
        if spec.interface is not None:
            raise ValueError("action_space=pysc2 (pysc2 calls: a function and its arguments) needs an actor-critic: "
                             "agent=ppo network=sc2le (experiment=sc2le)")
        network = spec.build_network()
        memory = None if replay is None else replay(obs_shape=spec.obs_shape, device=spec.device, seed=spec.seed,
                                                    streams=spec.num_envs, lookback=n_step)
        module = policy(network=network, optimizer=spec.optimizer, replay=memory)
        nstep = NStepAccumulator(n_step, module.gamma, spec.num_envs) if n_step > 1 else None
        return cls(module, spec.n_actions, epsilon, device=spec.device, seed=spec.seed, expert=spec.expert,
                   nstep=nstep, obs_shape=spec.obs_shape, action_mask=spec.action_mask, **hyperparameters)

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
        return t.unsqueeze(0) if t.dim() == len(self.obs_shape) else t

    def greedy(self, obs, mask: np.ndarray | None = None) -> np.ndarray:
        """Greedy actions for a batch of observations; ``mask`` (bool (n, n_actions)): only among
        the allowed actions of each row (None: those of :attr:`action_mask`, where set)."""
        if mask is None and self.action_mask is not None:  # the env's mask, read from the observations
            with torch.inference_mode():
                x = self.to_tensor(obs)
                return self.policy(x).masked_fill(~self.action_mask(x), float("-inf")).argmax(dim=1).cpu().numpy()
        if self._numpy_q is not None and mask is None:
            x = np.asarray(obs, dtype=np.float32)
            x = x[None] if x.ndim == len(self.obs_shape) else x
            q = self._numpy_q(x) if len(x) <= NUMPY_ACTING_ROWS else None
            if q is not None:
                return q.argmax(axis=1)
        with torch.inference_mode():
            q = self.policy(self.to_tensor(obs))
            if mask is not None:
                q = q.masked_fill(~torch.as_tensor(np.asarray(mask, bool), device=q.device), float("-inf"))
            return q.argmax(dim=1).cpu().numpy()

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

    @property
    def needs_infos(self) -> bool:
        """Infos are read only by the scripted expert, during supervised episodes."""
        return self.supervised

    def reset_streams(self, streams) -> None:
        """New episodes begin in these env streams (a flat agent keeps no per-stream state)."""

    def act_batch(self, obs, infos: list[dict] | None = None, streams=None, masks=None,
                  explore_masks=None) -> np.ndarray:
        """Actions for a batch of observations (one per env): the expert's during supervised
        episodes, else epsilon-greedy with one batched forward pass. ``streams`` (which env each
        row is) matters only to agents with per-env state; ``masks`` (bool (n, n_actions), each
        row with at least one allowed action) restricts greedy and random choices alike;
        ``explore_masks`` (same form) restricts only the random ones (in place of ``masks``)."""
        if self.supervised:
            infos = infos or [{}] * len(obs)
            return np.array([self.expert(o, i) for o, i in zip(obs, infos)], dtype=np.int64)
        if masks is None and self.action_mask is not None:
            masks = self.action_mask(self.to_tensor(obs)).cpu().numpy()
        greedy = self.greedy if masks is None else (lambda x: self.greedy(x, masks))
        if not self.learning:
            return greedy(obs)
        return epsilon_greedy(self.rng, greedy, obs, self.epsilon(self.steps), self.n_actions,
                              masks if explore_masks is None else explore_masks)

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
        if self.policy.replay is None:
            raise RuntimeError("this agent was built for acting only (no replay): it cannot learn")
        if self.nstep is None:
            # the expert's transitions are marked for the margin loss (DQNPolicy.margin) and for a
            # replay that keeps them (replay.keep_expert)
            expert = {"expert": self.supervised} if self.marks_experts else {}
            self.policy.replay.add_batch(obs, actions, rewards, next_obs, terminated, **expert)
        else:
            truncated = np.zeros(len(actions), bool) if truncated is None else truncated
            expert, marked = self.supervised, self.marks_experts  # each n-step transition: its first step's mark
            done = [(i, tr) for i in range(len(actions))
                    for tr in self.nstep.push(i, obs[i], actions[i], rewards[i], next_obs[i], terminated[i],
                                              truncated[i], expert)]
            replay = self.policy.replay
            if type(replay) is ReplayBuffer and replay.next_mask is None and 1 < len(done) <= replay.capacity:
                # one write of the step's transitions, in the order single stores would make (a
                # frame replay keeps them one at a time: it links each to its stream's last frame)
                trs = [tr for _, tr in done]
                replay.add_batch(np.stack([tr.obs for tr in trs]), np.array([tr.action for tr in trs]),
                                 np.array([tr.reward for tr in trs]), np.stack([tr.next_obs for tr in trs]),
                                 np.array([tr.terminated for tr in trs]), k=np.array([tr.k for tr in trs]),
                                 expert=np.array([tr.expert for tr in trs]) if marked else None)
            else:
                for i, tr in done:
                    self.policy.store(tr.obs, tr.action, tr.reward, tr.next_obs, tr.terminated, tr.k, stream=i,
                                      expert=tr.expert if marked else None)
        self.advance(len(actions))

    @property
    def marks_experts(self) -> bool:
        """Whether stored transitions say if the expert chose them: for the margin loss, or for a
        replay that keeps the demonstrations."""
        return self.policy.margin > 0 or getattr(self.policy.replay, "keep_expert", False)

    @property
    def n_step(self) -> int:
        """The n of the n-step returns (1: one-step transitions)."""
        return 1 if self.nstep is None else self.nstep.n

    def store(self, obs, action: int, reward: float, next_obs, terminated: bool, k: int = 1, stream: int = 0,
              next_mask=None) -> None:
        """Store one k-step transition as it is (a controller's skill transition, say; ``next_mask``:
        the actions allowed in ``next_obs``); the steps it spans are counted by :meth:`advance`."""
        if self.learning:
            self.policy.store(obs, action, reward, next_obs, terminated, k, stream=stream, next_mask=next_mask)

    def advance(self, n: int) -> None:
        """Count ``n`` env steps; run the gradient steps and step-unit target copies they cross."""
        before = self.steps
        self.steps += int(n)
        if self.steps >= self.learning_starts and len(self.policy.replay) > 0:
            first = max(before, self.learning_starts - 1)
            n_updates = (self.steps // self.train_frequency - first // self.train_frequency) * self.gradient_steps
            if n_updates > 0:  # no target copy falls between these steps: they go as one burst
                self._burst(n_updates)
        period = self.target_update_period
        if self.target_update_unit == "steps" and self.steps // period > before // period:
            self.policy.update_target()

    def _burst(self, n: int) -> None:
        """``n`` gradient steps between two target copies; their losses and Qs enter :meth:`pop_stats`."""
        loss_sum, q_sum = self.policy.optimise_many(n, self.batch_size)
        self._loss_sum += loss_sum
        self._q_sum += q_sum
        self._n_losses += n

    def end_episode(self) -> None:
        """Count a finished learning episode; copy the target network on the report's schedule."""
        if not self.learning:
            return
        self.episodes += 1
        if self.target_update_unit == "episodes" and self.episodes % self.target_update_period == 0:
            self.policy.update_target()
        if self.pretrain_steps and self.episodes == self.supervised_episodes:
            self.pretrain()

    def pretrain(self) -> None:
        """DQfD's pre-training: ``pretrain_steps`` gradient steps on the replay as it stands (the
        demonstrations, at the end of the supervised episodes), in bursts between target copies.
        Their losses enter the next :meth:`pop_stats`. A resumed run past that episode has them in
        its checkpoint: they run exactly once."""
        if len(self.policy.replay) < self.batch_size:
            raise RuntimeError(f"agent.pretrain_steps: the replay holds {len(self.policy.replay)} transitions after "
                               f"{self.supervised_episodes} supervised episodes, fewer than one batch "
                               f"({self.batch_size}); raise agent.supervised_episodes")
        by_steps = self.target_update_unit == "steps"
        period = max(1, self.target_update_period * self.gradient_steps // self.train_frequency) if by_steps \
            else self.pretrain_steps
        self.policy.update_target()
        # a bar only on a terminal (disable=None), like the train loop's
        with tqdm(total=self.pretrain_steps, desc=f"pre-train on {len(self.policy.replay)} demonstrations",
                  unit="step", disable=None, leave=False, dynamic_ncols=True) as bar:
            for start in range(0, self.pretrain_steps, period):
                n = min(period, self.pretrain_steps - start)
                self._burst(n)
                self.policy.update_target()
                bar.update(n)

    def pop_stats(self) -> dict[str, float]:
        """Mean loss and mean Q since the last call (NaN if no update happened; one host sync)
        and the current epsilon.

        Raises FloatingPointError when an update since the last call gave a non-finite loss or
        left a non-finite weight: the caller stops before anything of the diverged state is saved.
        """
        stats = {"train/epsilon": self.current_epsilon, "train/loss": float("nan"), "train/mean_q": float("nan")}
        since, self._stats_since = self._stats_since, self.steps
        if self._n_losses:
            loss = (self._loss_sum / self._n_losses).item()
            stats["train/loss"] = loss
            stats["train/mean_q"] = (self._q_sum / self._n_losses).item()
            self._loss_sum.zero_()
            self._q_sum.zero_()
            self._n_losses = 0
            check_diverged(loss, self.policy.network.parameters(), since, self.steps, self.episodes,
                           "lower optim.lr, keep agent.policy.grad_clip > 0 or use agent.policy.loss=huber")
        return stats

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
