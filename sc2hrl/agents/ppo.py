"""PPO (Schulman et al. 2017), the actor-critic family the published SC2 agents came from.

Clipped PPO as CleanRL's ``ppo.py`` reads: ``rollout_steps`` steps of every env stream are
collected with the current policy, then ``epochs`` passes of ``minibatches`` minibatches optimise
the clipped surrogate, the value error and an entropy bonus on GAE(lambda) advantages
(normalised per minibatch), with the gradient norm clipped and the learning rate optionally
annealed to 0 over ``anneal_steps``. A time-limit truncation bootstraps from the value of the
episode's final state (:func:`sc2hrl.learning.ppo.gae`). In testing mode the agent takes the most
likely action (``sample_in_eval``: samples instead). The network is any ``obs -> (logits, value)``
module (``network=actor_critic``); a network with an ``interface`` (``network=sc2le`` over
``action_space=pysc2``) acts with pysc2 calls, a vector per step (``sc2hrl.learning.calls``).

``precision=bfloat16`` runs the network's forward passes (acting and learning) under
``torch.autocast`` in bfloat16: the weights, the optimiser and everything after the network's outputs
(distributions, advantages, losses) stay float32. On a CPU with AVX512-BF16 (or any recent GPU) the
convolutions and matrix products run about twice as fast (the generic agent's whole training loop 1.3-1.7x
on 64 worlds, ``benchmarks/sc2le_speed.py --precision bfloat16``); the rounding is bfloat16's 8 bits of mantissa.
"""

from __future__ import annotations

import numpy as np
import torch
from torch.distributions import Categorical

from sc2hrl.agents.base import AgentSpec, check_diverged
from sc2hrl.learning.calls import call_distribution
from sc2hrl.learning.optim import make_optimizer
from sc2hrl.learning.ppo import clipped_loss, explained_variance, gae

PRECISIONS = {"float32": None, "bfloat16": torch.bfloat16}  # agent.precision -> autocast dtype (None: off)
STATS = ("loss", "policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction")


class PPOAgent:
    """Acts with a categorical policy, learns from on-policy rollouts (see the module docstring).

    Args:
        network: ``obs -> (logits (B, n_actions), value (B,))``.
        optimizer: built over ``network``'s parameters.
        n_actions, obs_shape, num_envs: the spaces and the env streams of the rollout.
        rollout_steps: steps per env stream between updates (the rollout is T x num_envs).
        epochs, minibatches: passes over the rollout and minibatches per pass.
        gamma, gae_lambda: discount and GAE's lambda.
        clip: the ratio (and, with ``clip_value``, value) clipping range.
        value_coef, entropy_coef: weights of the value loss and of the entropy bonus.
        max_grad_norm: global gradient norm clip (0: none).
        normalize_advantages: advantages to zero mean, unit std per minibatch.
        anneal_steps: anneal the learning rate linearly to 0 over this many env steps (null: constant).
        sample_in_eval: testing mode samples from the policy instead of taking its argmax.
        make_dist: ``logits -> distribution`` for structured actions (``sample``, ``mode``, ``log_prob``,
            ``entropy(actions)``); None: a categorical over ``n_actions``.
        action_shape: the shape of one action (``()`` for a categorical one).
        precision: ``float32`` or ``bfloat16`` (the network's forward passes under autocast; see the
            module docstring).
    """

    needs_infos = False

    def __init__(self, network: torch.nn.Module, optimizer: torch.optim.Optimizer, n_actions: int,
                 obs_shape: tuple[int, ...], num_envs: int = 1, rollout_steps: int = 128, epochs: int = 4,
                 minibatches: int = 4, gamma: float = 0.99, gae_lambda: float = 0.95, clip: float = 0.2,
                 value_coef: float = 0.5, entropy_coef: float = 0.01, max_grad_norm: float = 0.5,
                 clip_value: bool = True, normalize_advantages: bool = True, anneal_steps: int | None = None,
                 sample_in_eval: bool = False, device: str | torch.device = "cpu", seed: int = 0,
                 make_dist=None, action_shape: tuple[int, ...] = (), precision: str = "float32"):
        if precision not in PRECISIONS:
            raise ValueError(f"agent.precision must be one of {sorted(PRECISIONS)}, got {precision!r}")
        if rollout_steps < 1 or epochs < 1 or minibatches < 1:
            raise ValueError("agent.rollout_steps, agent.epochs and agent.minibatches must be >= 1")
        if minibatches > rollout_steps * num_envs:
            raise ValueError(f"agent.minibatches ({minibatches}) exceeds the rollout's "
                             f"{rollout_steps} x {num_envs} transitions")
        self.network, self.optimizer = network, optimizer
        self.params = list(network.parameters())
        self.n_actions, self.obs_shape, self.num_envs = int(n_actions), tuple(obs_shape), int(num_envs)
        self.T, self.epochs, self.minibatches = int(rollout_steps), int(epochs), int(minibatches)
        self.gamma, self.lam, self.clip = float(gamma), float(gae_lambda), float(clip)
        self.value_coef, self.entropy_coef, self.max_grad_norm = float(value_coef), float(entropy_coef), float(max_grad_norm)
        self.clip_value, self.normalize_advantages = bool(clip_value), bool(normalize_advantages)
        self.anneal_steps, self.sample_in_eval = anneal_steps, bool(sample_in_eval)
        self.device = torch.device(device)
        self._autocast = PRECISIONS[precision]
        self.lr0 = [g["lr"] for g in optimizer.param_groups]
        self.gen = torch.Generator(device=self.device).manual_seed(int(seed))
        self.eval_gen = torch.Generator(device=self.device).manual_seed(int(seed) + 1)
        shape = (self.T, self.num_envs)
        self.obs: torch.Tensor | None = None  # allocated at the first step, in the observations' dtype
        self.make_dist, self.action_shape = make_dist, tuple(action_shape)
        self.actions = torch.zeros((*shape, *self.action_shape), dtype=torch.int64, device=self.device)
        self.logprobs, self.values, self.rewards, self.boot = (torch.zeros(shape, device=self.device) for _ in range(4))
        self.terminated = torch.zeros(shape, dtype=torch.bool, device=self.device)
        self.truncated = torch.zeros_like(self.terminated)
        self.t, self.steps, self.episodes, self.updates = 0, 0, 0, 0
        self.learning = True
        self._pending: tuple[torch.Tensor, torch.Tensor, torch.Tensor] | None = None
        self._sums: dict[str, float] = {}
        self._n = 0
        self._explained = float("nan")
        self._since = 0

    @classmethod
    def from_spec(cls, spec: AgentSpec, **hyperparameters) -> PPOAgent:
        """The ``network`` group's actor-critic for the spec's sizes, the ``optim`` group over it."""
        spec.refuse_action_mask("ppo")
        network = spec.build_network()
        probe = network(torch.zeros((1, *spec.obs_shape), device=spec.device))
        if not (isinstance(probe, tuple) and len(probe) == 2):
            raise ValueError("agent=ppo needs an actor-critic network, obs -> (logits, value): network=actor_critic")
        interface = getattr(network, "interface", None)
        if (interface is None) != (spec.interface is None):
            raise ValueError("action_space=pysc2 and network=sc2le go together (experiment=sc2le)")
        structured = {} if interface is None else {"make_dist": call_distribution(interface),
                                                    "action_shape": (len(interface.nvec),)}
        return cls(network, make_optimizer(spec.optimizer, list(network.parameters())), spec.n_actions,
                   spec.obs_shape, spec.num_envs, device=spec.device, seed=spec.seed, **structured, **hyperparameters)

    # -- modes ----------------------------------------------------------------------------
    def train(self) -> PPOAgent:
        self.learning = True
        self.network.train()
        return self

    def eval(self) -> PPOAgent:
        self.learning = False
        self.network.eval()
        return self

    def reset_streams(self, streams) -> None:
        """No per-stream state (the rollout keeps its rows by position)."""

    # -- acting ---------------------------------------------------------------------------
    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The network's ``(logits, value)`` in float32, its forward pass under ``precision``."""
        if self._autocast is None:
            return self.network(obs)
        with torch.autocast(self.device.type, dtype=self._autocast):
            logits, value = self.network(obs)
        return logits.float(), value.float()

    def _tensor(self, obs) -> torch.Tensor:
        t = torch.as_tensor(np.asarray(obs), device=self.device).float()
        return t.unsqueeze(0) if t.dim() == len(self.obs_shape) else t

    def act_batch(self, obs, infos=None, streams=None) -> np.ndarray:
        """Sampled actions while learning (their log-probabilities and values kept for the rollout);
        the most likely ones in testing mode (or sampled, with ``sample_in_eval``)."""
        with torch.inference_mode():
            logits, value = self.forward(self._tensor(obs))
        if self.make_dist is not None:  # structured actions (pysc2 calls)
            dist = self.make_dist(logits)
            if not self.learning:
                return (dist.sample(self.eval_gen) if self.sample_in_eval else dist.mode()).cpu().numpy()
            action = dist.sample(self.gen)
            self._pending = (action, dist.log_prob(action), value)
            return action.cpu().numpy()
        if not self.learning:
            if not self.sample_in_eval:
                return logits.argmax(dim=1).cpu().numpy()
            return torch.multinomial(torch.softmax(logits, 1), 1, generator=self.eval_gen).squeeze(1).cpu().numpy()
        dist = Categorical(logits=logits)
        action = torch.multinomial(dist.probs, 1, generator=self.gen).squeeze(1)
        self._pending = (action, dist.log_prob(action), value)
        return action.cpu().numpy()

    def act(self, obs, info: dict | None = None):
        """One action for one observation (testing-mode semantics follow :attr:`learning`)."""
        action = self.act_batch(np.asarray(obs)[None])[0]
        return action if self.action_shape else int(action)

    # -- learning -------------------------------------------------------------------------
    def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated=None) -> None:
        """Write one step of every stream into the rollout; a full rollout triggers the update."""
        if not self.learning:
            return
        if self._pending is None or len(self._pending[0]) != self.num_envs:
            raise RuntimeError("PPOAgent.observe_batch without a learning-mode act_batch over all env streams")
        action, logprob, value = self._pending
        self._pending = None
        obs = torch.as_tensor(np.asarray(obs), device=self.device)
        if self.obs is None:
            self.obs = torch.zeros((self.T, self.num_envs, *self.obs_shape), dtype=obs.dtype, device=self.device)
        t = self.t
        self.obs[t], self.actions[t], self.logprobs[t], self.values[t] = obs, action, logprob, value
        self.rewards[t] = torch.as_tensor(np.asarray(rewards, dtype=np.float32), device=self.device)
        self.terminated[t] = torch.as_tensor(np.asarray(terminated, dtype=bool), device=self.device)
        trunc = np.zeros(self.num_envs, bool) if truncated is None else np.asarray(truncated, dtype=bool)
        self.truncated[t] = torch.as_tensor(trunc, device=self.device)
        if trunc.any():  # a time limit: bootstrap from the value of the episode's final state
            with torch.inference_mode():
                self.boot[t, torch.as_tensor(trunc)] = self.forward(self._tensor(np.asarray(next_obs)[trunc]))[1]
        self.t += 1
        self.steps += self.num_envs
        if self.t == self.T:
            self._update(next_obs)
            self.t = 0

    def _update(self, next_obs) -> None:
        with torch.no_grad():
            last = self.forward(self._tensor(next_obs))[1]
        next_values = torch.cat([self.values[1:], last[None]])
        next_values = torch.where(self.truncated, self.boot, next_values)
        advantages, returns = gae(self.rewards, self.values, next_values, self.terminated, self.truncated,
                                  self.gamma, self.lam)
        if self.anneal_steps:
            frac = max(0.0, 1.0 - self.steps / float(self.anneal_steps))
            for group, lr0 in zip(self.optimizer.param_groups, self.lr0):
                group["lr"] = lr0 * frac
        b = self.T * self.num_envs
        flat = (self.obs.reshape(b, *self.obs_shape), self.actions.reshape(b, *self.action_shape), self.logprobs.reshape(b),
                advantages.reshape(b), returns.reshape(b), self.values.reshape(b))
        for _ in range(self.epochs):
            for idx in torch.randperm(b, generator=self.gen, device=self.device).tensor_split(self.minibatches):
                self._minibatch(*(x[idx] for x in flat))
        self._explained = explained_variance(self.values.reshape(b), returns.reshape(b))
        self.updates += 1

    def _minibatch(self, obs, actions, old_logprob, advantages, returns, old_values) -> None:
        logits, values = self.forward(obs.float())
        if self.make_dist is not None:
            dist = self.make_dist(logits)
            logprob, entropy = dist.log_prob(actions), dist.entropy(actions)
        else:
            dist = Categorical(logits=logits)
            logprob, entropy = dist.log_prob(actions), dist.entropy()
        if self.normalize_advantages and len(advantages) > 1:
            advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
        loss, stats = clipped_loss(logprob, old_logprob, advantages, values, old_values, returns,
                                   entropy, self.clip, self.value_coef, self.entropy_coef, self.clip_value)
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        if self.max_grad_norm > 0:
            torch.nn.utils.clip_grad_norm_(self.params, self.max_grad_norm)
        self.optimizer.step()
        for key, value in (("loss", loss.detach()), *stats.items()):
            self._sums[key] = self._sums.get(key, 0.0) + float(value)
        self._n += 1

    def end_episode(self) -> None:
        if self.learning:
            self.episodes += 1

    def pop_stats(self) -> dict[str, float]:
        """Means over the minibatches since the last call (NaN where no update ran), explained
        variance of the last rollout, the learning rate. A non-finite loss or weight raises
        FloatingPointError (the training loop then saves nothing of it)."""
        nan = float("nan")
        stats = {f"train/{k}": (self._sums.get(k, 0.0) / self._n if self._n else nan) for k in STATS}
        stats["train/explained_variance"] = self._explained if self._n else nan
        stats["train/lr"] = float(self.optimizer.param_groups[0]["lr"])
        since, self._since = self._since, self.steps
        if self._n:
            check_diverged(stats["train/loss"], self.params, since, self.steps, self.episodes, "lower optim.lr")
        self._sums, self._n = {}, 0
        return stats

    # -- state ----------------------------------------------------------------------------
    def get_state(self, with_replay: bool = False) -> dict:
        """Network, optimiser, sampler, counters; ``with_replay``: the unfinished rollout too (an
        exact resume; without it a resume starts a fresh rollout)."""
        state = {"steps": self.steps, "episodes": self.episodes, "updates": self.updates,
                 "network": self.network.state_dict(), "optimizer": self.optimizer.state_dict(),
                 "generator": self.gen.get_state(), "eval_generator": self.eval_gen.get_state()}
        if with_replay and self.obs is not None:
            t = self.t
            state["rollout"] = {"t": t, **{name: getattr(self, name)[:t].clone() for name in
                                           ("obs", "actions", "logprobs", "values", "rewards", "boot",
                                            "terminated", "truncated")}}
        return state

    def set_state(self, state: dict) -> None:
        self.network.load_state_dict(state["network"])
        if "optimizer" in state:  # a trained agent kept for acting (zoo/) has none
            self.optimizer.load_state_dict(state["optimizer"])
        self.gen.set_state(state["generator"])
        self.eval_gen.set_state(state["eval_generator"])
        self.steps, self.episodes, self.updates = int(state["steps"]), int(state["episodes"]), int(state["updates"])
        self._since = self.steps
        rollout = state.get("rollout")
        self.t = 0
        if rollout is not None:
            self.t = int(rollout["t"])
            if self.obs is None:
                self.obs = torch.zeros((self.T, self.num_envs, *self.obs_shape), dtype=rollout["obs"].dtype,
                                       device=self.device)
            for name in ("obs", "actions", "logprobs", "values", "rewards", "boot", "terminated", "truncated"):
                getattr(self, name)[: self.t] = rollout[name].to(self.device)


