"""The agent interface every loop is written against, and what an agent is built from.

Two protocols, as in Acme's actor/learner split:

- :class:`Actor`: acting only. Evaluation, GIF export, distillation's data collection and the
  pysc2 adapter (:class:`~sc2hrl.loops.pysc2_agent.TrainedAgent`) use nothing else, so they never
  touch an optimiser or a replay.
- :class:`Agent`: an actor that also learns from what it observes, counts its steps and episodes,
  reports scalars and saves/restores its whole state (one checkpoint dict). The training loop
  uses nothing else.

An agent option of the ``agent`` config group is a ``_target_`` node whose target is a callable
``(spec: AgentSpec, **hyperparameters) -> Agent`` (by convention the classmethod
``from_spec``). :class:`AgentSpec` carries what only the env and the run know at call time:
observation shape, number of actions, env streams, device, seed, the network factory (the
``network`` group, built with ``in_shape``/``n_actions``), the optimiser partial (the ``optim``
group) and the env itself. Nested collaborator nodes (a policy module, skills) arrive as
partials (``_partial_: true``) that ``from_spec`` completes with those sizes; the ``replay`` and
``schedule`` groups are handed in as ``replay`` and ``epsilon`` when the target accepts them
(``sc2hrl.wiring.agents.build_agent``). Adding an agent is one class with ``from_spec`` plus one
YAML file naming it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
import torch


@runtime_checkable
class Actor(Protocol):
    """Chooses actions for a batch of env streams, in learning (exploring) or testing mode."""

    learning: bool  # True in learning mode (explores), False in testing mode (greedy)

    @property
    def needs_infos(self) -> bool:
        """Whether :meth:`act_batch` must be given the step infos (they cost a split per step)."""

    def train(self) -> Actor:
        """Learning mode; returns self."""

    def eval(self) -> Actor:
        """Testing mode (greedy, nothing stored or optimised); returns self."""

    def act_batch(self, obs: np.ndarray, infos: Sequence[dict] | None = None,
                  streams: Sequence[int] | None = None) -> np.ndarray:
        """One action index per row of ``obs``; ``streams`` says which env each row is (default
        ``range(len(obs))``), for agents that keep per-env state."""

    def reset_streams(self, streams: Sequence[int]) -> None:
        """New episodes begin in these env streams."""


@runtime_checkable
class Agent(Actor, Protocol):
    """An actor that learns: what the training loop and checkpoints use."""

    steps: int  # env steps observed in learning mode (over all streams)
    episodes: int  # learning episodes finished

    def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated) -> None:
        """One transition per env stream (learning mode only); learns on its own schedule."""

    def end_episode(self) -> None:
        """One learning episode finished (some schedules count episodes)."""

    def pop_stats(self) -> dict[str, float]:
        """Scalars since the last call, TensorBoard tags as keys (``train/loss``, ``train/epsilon``,
        ``options/...``); the loop logs them per episode. NaN where nothing happened."""

    def get_state(self, with_replay: bool = False) -> dict:
        """Everything needed to continue exactly: networks, optimiser, counters, rngs (replay opt.)."""

    def set_state(self, state: dict) -> None:
        """Restore :meth:`get_state`'s dict."""


@dataclass(frozen=True)
class AgentSpec:
    """What an agent is built for, known only at call time (see the module docstring).

    Args:
        obs_shape: shape of one observation.
        n_actions: size of the discrete action space.
        num_envs: env streams the agent acts in (training).
        device: torch device of networks and replay.
        seed: the run's seed (exploration rng, replay sampler).
        network: ``(in_shape, n_actions) -> nn.Module`` on ``device`` (the ``network`` group).
        optimizer: ``params -> torch.optim.Optimizer`` (the ``optim`` group, a partial).
        expert: the env's scripted expert ``(obs, info) -> action`` or None.
        env: one (sub-)env of the run, for agents that need more than sizes (with
            ``env.batched=true`` the batched vector env itself).
        action_mask: the env's allowed actions as a function of the observation alone, ``float
            obs batch (tensor) -> bool (batch, n_actions)`` (``action_space.mask_own_cell``,
            ``mask_off_objective``), or None.
        interface: the env's pysc2-call interface (``action_space=pysc2``: ``sc2hrl.envs.sc2le``;
            ``n_actions`` is then its number of functions), or None for a discrete action space.
    """

    obs_shape: tuple[int, ...]
    n_actions: int
    num_envs: int = 1
    device: torch.device = torch.device("cpu")
    seed: int = 0
    network: Callable[[Sequence[int], int], torch.nn.Module] | None = None
    optimizer: Callable[..., torch.optim.Optimizer] | None = None
    expert: Callable[[Any, dict], int] | None = None
    env: Any = None
    action_mask: Callable[[torch.Tensor], torch.Tensor] | None = None
    interface: Any = None

    def refuse_action_mask(self, agent: str) -> None:
        """A clear error for an agent that does not read :attr:`action_mask`."""
        if self.action_mask is not None:
            raise ValueError(f"action_space.mask_own_cell / mask_off_objective: agent={agent} does not mask "
                             "actions (agent=dqn does)")

    def replace(self, **changes) -> AgentSpec:
        """A copy with some fields changed (e.g. a controller's ``n_actions``)."""
        return dataclasses.replace(self, **changes)

    def build_network(self, n_actions: int | None = None) -> torch.nn.Module:
        """The run's network for this spec's observation and ``n_actions`` (default: the spec's)."""
        if self.network is None:
            raise ValueError("this AgentSpec has no network factory")
        return self.network(self.obs_shape, self.n_actions if n_actions is None else n_actions)


def check_diverged(loss: float, params, since: int, steps: int, episodes: int, hint: str) -> None:
    """Raise FloatingPointError when the mean ``loss`` of the updates between env steps ``since`` and
    ``steps`` is not finite or a weight of ``params`` is not (one host sync); the shared divergence
    check of the agents' ``pop_stats``, so the training loop saves nothing diverged."""
    finite = torch.stack([p.isfinite().all() for p in params]).all().item()
    if not math.isfinite(loss) or not finite:
        what = f"the loss became {loss}" if not math.isfinite(loss) else "a weight became non-finite"
        raise FloatingPointError(f"training diverged: {what} between env steps {since} and {steps} "
                                 f"(episode {episodes}); {hint}")


def epsilon_greedy(rng: np.random.Generator, greedy: Callable[[np.ndarray], np.ndarray], obs: np.ndarray,
                   epsilon: float, n_actions: int, mask: np.ndarray | None = None) -> np.ndarray:
    """With probability ``epsilon`` per row a uniform action, else ``greedy(obs)`` (skipped when
    every row explores). ``mask`` (bool (n, n_actions)): the allowed actions of each row; a random
    action is then uniform over them (``greedy`` must respect the mask itself). The one
    epsilon-greedy of the code base."""
    n = len(obs)
    if epsilon <= 0.0:
        return greedy(obs)
    if n == 1 and mask is None:  # one env: the same draw as rng.random(1), without the array work
        u1 = rng.random()
        if u1 < epsilon:
            return np.array([min(int(u1 * (n_actions / epsilon)), n_actions - 1)], dtype=np.int64)
        return greedy(obs)
    u = rng.random(n)
    explore = u < epsilon
    if mask is None:  # u / epsilon is uniform on [0, 1) where u < epsilon: the random action from the same draw
        randoms = np.minimum((u * (n_actions / epsilon)).astype(np.int64), n_actions - 1)
    else:  # the largest of uniform draws over the allowed actions: a uniform choice among them
        randoms = (rng.random((n, n_actions)) * np.asarray(mask, bool)).argmax(axis=1)
    if explore.all():
        return randoms
    return np.where(explore, randoms, greedy(obs))
