"""The DQN policy module: network, target network, optimiser and replay, as in the report.

Its methods are the report's: forward pass, store transition, sample a mini-batch, best
action values of a batch, TD target, optimise on a batch. It knows nothing of envs or Hydra.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable

import torch
import torch.nn.functional as F
from torch import nn

from sc2hrl.learning.flat_step import FlatMLPBurst
from sc2hrl.learning.mlp_step import relu_mlp_q_grads
from sc2hrl.learning.optim import OptimizerStep, clip_grad_norm, make_optimizer
from sc2hrl.learning.replay import Batch, ReplayBuffer

LOSSES = {"huber": F.smooth_l1_loss, "mse": F.mse_loss}
# One sampled chunk of a burst: at most this many rows (the target forward's activations stay in
# cache; measured in benchmarks/update_step.py) and observation elements (16 MiB of float32).
CHUNK_ROWS, CHUNK_ELEMENTS = 1024, 1 << 22


class DQNPolicy(nn.Module):
    """Q-learning on a network with a periodically copied target network.

    Args:
        network: the online Q network, ``obs -> (batch, n_actions)``; the target is a copy.
        optimizer: a partial ``params -> torch.optim.Optimizer`` (Hydra ``_partial_: true``).
        replay: the replay buffer transitions are stored in and sampled from (None: acting only).
        gamma: discount; a transition spanning ``k`` steps bootstraps with ``gamma**k``.
        loss: ``huber`` or ``mse`` on the TD error.
        double_dqn: evaluate the online argmax with the target network (van Hasselt 2016).
        grad_clip: max global grad norm (0 disables).
        margin: DQfD's large-margin loss on the transitions a scripted expert acted in (Hester et
            al. 2018): ``max_a [Q(s, a) + margin * (a != a_E)] - Q(s, a_E)``, averaged over the
            expert rows of a batch and added with weight ``margin_weight``; it makes the greedy
            action the expert's wherever the demonstrations reach (0 disables; DQfD: 0.8, 1.0).
    """

    def __init__(self, network: nn.Module, optimizer: Callable, replay: ReplayBuffer | None,
                 gamma: float = 0.99, loss: str = "huber", double_dqn: bool = False,
                 grad_clip: float = 10.0, margin: float = 0.0, margin_weight: float = 1.0):
        super().__init__()
        loss = str(getattr(loss, "value", loss))  # a config enum or a plain string
        if loss not in LOSSES:
            raise ValueError(f"agent.policy.loss: unknown loss {loss!r}, choose one of {sorted(LOSSES)}")
        self.network = network
        self.target = copy.deepcopy(network)
        self.target.requires_grad_(False)
        self.target.eval()
        self.params = list(self.network.parameters())
        self.optimizer = make_optimizer(optimizer, self.params)
        self._optimizer_step = OptimizerStep(self.optimizer)
        # online and target tensors in the same order, for a copy without building state dicts
        self._online_tensors = self.params + list(self.network.buffers())
        self._target_tensors = list(self.target.parameters()) + list(self.target.buffers())
        self.replay = replay
        self.gamma = float(gamma)
        self.loss_name = loss
        self.loss_fn = LOSSES[loss]
        self.double_dqn = bool(double_dqn)
        self.grad_clip = float(grad_clip)
        if margin < 0 or margin_weight < 0:
            raise ValueError(f"agent.policy.margin and margin_weight must be >= 0, got {margin}, {margin_weight}")
        if margin > 0 and replay is not None and not hasattr(replay, "expert"):
            raise ValueError(f"agent.policy.margin needs a replay that marks expert transitions (replay=uniform "
                             f"or frames), not {type(replay).__name__}")
        self.margin, self.margin_weight = float(margin), float(margin_weight)
        # obs batch -> bool (batch, n_actions), the allowed actions where the replay keeps no masks
        # (DQNAgent sets it from action_space.mask_own_cell): the TD target maximises over them
        self.action_mask: Callable[[torch.Tensor], torch.Tensor] | None = None
        self.fast_step = True  # False: every gradient step through autograd (tests compare the two)
        self.flat_burst = True  # False: optimise_many's steps one by one through _step (tests compare the two)
        self._flat: FlatMLPBurst | None = None
        self.updates = 0

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """Q values of the online network."""
        return self.network(obs)

    def store(self, obs, action: int, reward: float, next_obs, terminated: bool, k: int = 1,
              stream: int = 0, next_mask=None, expert: bool | None = None) -> None:
        """Store one (possibly k-step) transition of env ``stream`` in the replay (``next_mask``:
        the actions allowed in ``next_obs``, for a target that maximises over those only;
        ``expert``: whether a scripted expert chose ``action``, for the margin loss)."""
        extra = {} if next_mask is None else {"next_mask": next_mask}
        if extra and not hasattr(self.replay, "next_mask"):
            raise ValueError(f"{type(self.replay).__name__} keeps no action masks: use replay=uniform "
                             "with agent.initiation_sets=true")
        if expert is not None:
            extra["expert"] = expert
        self.replay.add(obs, action, reward, next_obs, terminated, k, stream=stream, **extra)

    def sample(self, batch_size: int) -> Batch:
        """A uniform mini-batch from the replay."""
        return self.replay.sample(batch_size)

    @torch.no_grad()
    def best_values(self, next_obs: torch.Tensor, q_target: torch.Tensor | None = None,
                    next_mask: torch.Tensor | None = None) -> torch.Tensor:
        """``max_a' Q_target(s', a')``, or with Double DQN ``Q_target(s', argmax_a' Q(s', a'))``
        (``q_target``: ``Q_target(s')`` when already computed; ``next_mask``: bool (batch,
        n_actions), the max and argmax run over the allowed actions only, a row allowing none
        allows all)."""
        q_target = self.target(next_obs) if q_target is None else q_target
        blocked = None if next_mask is None else ~(next_mask | ~next_mask.any(dim=1, keepdim=True))
        if self.double_dqn:
            online = self.network(next_obs)
            best = (online if blocked is None else online.masked_fill(blocked, float("-inf"))).argmax(1, keepdim=True)
            return q_target.gather(1, best).squeeze(1)
        return (q_target if blocked is None else q_target.masked_fill(blocked, float("-inf"))).max(dim=1).values

    @torch.no_grad()
    def td_target(self, reward: torch.Tensor, next_obs: torch.Tensor, terminated: torch.Tensor,
                  k: torch.Tensor | None = None, q_target: torch.Tensor | None = None,
                  next_mask: torch.Tensor | None = None) -> torch.Tensor:
        """``y = R + gamma**k * (1 - terminated) * best_values(s')`` (k = 1 for one-step)."""
        discount = self.gamma if k is None else torch.pow(self.gamma, k)
        return reward + discount * (1.0 - terminated) * self.best_values(next_obs, q_target, next_mask)

    def optimise(self, batch: Batch) -> tuple[torch.Tensor, torch.Tensor]:
        """One gradient step on a batch; returns detached (loss, mean Q) without a host sync."""
        y = self.td_target(batch.reward, batch.next_obs, batch.terminated, batch.k,
                           next_mask=self.next_masks(batch.next_obs, batch.next_mask))
        loss, q = self._step(batch.obs, batch.action, y, batch.expert)
        return loss, q.mean()

    def next_masks(self, next_obs: torch.Tensor, stored: torch.Tensor | None) -> torch.Tensor | None:
        """The allowed actions in ``next_obs``: the replay's masks where it keeps them, else
        :attr:`action_mask` of the observations (None: all)."""
        if stored is not None or self.action_mask is None:
            return stored
        return self.action_mask(next_obs)

    def margin_loss(self, q_all: torch.Tensor, action: torch.Tensor, expert: torch.Tensor) -> torch.Tensor:
        """DQfD's supervised loss, the mean over the expert rows (0 in a batch without one)."""
        q = q_all.gather(1, action.unsqueeze(1)).squeeze(1)
        margins = torch.full_like(q_all, self.margin).scatter_(1, action.unsqueeze(1), 0.0)
        per_row = (q_all + margins).max(dim=1).values - q
        weight = expert.float()
        return (per_row * weight).sum() / weight.sum().clamp(min=1.0)

    def _relu_linears(self) -> list[nn.Linear] | None:
        """The layers of a ReLU MLP whose gradient step ``relu_mlp_q_grads`` can write out: every
        parameter one of theirs, float32, trainable, with no gradient hooks (else None: autograd)."""
        get = getattr(self.network, "relu_linears", None)
        linears = get() if self.fast_step and get is not None else None
        if linears is None:
            return None
        if len(self.params) != 2 * len(linears) or any(
                p.dtype != torch.float32 or not p.requires_grad or p._backward_hooks
                or getattr(p, "_post_accumulate_grad_hooks", None) for p in self.params):
            return None
        return linears

    def _step(self, obs: torch.Tensor, action: torch.Tensor, y: torch.Tensor,
              expert: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """The gradient step towards TD targets ``y`` (plus the margin loss on ``expert`` rows);
        returns the detached loss and Q(s, a)."""
        margin = self.margin > 0 and expert is not None
        linears = None if margin else self._relu_linears()
        if linears is not None:  # a ReLU MLP on the TD loss alone: the backward pass written out
            loss, q = relu_mlp_q_grads(linears, obs, action, y, self.loss_name)
        else:
            q_all = self.network(obs)
            q = q_all.gather(1, action.unsqueeze(1)).squeeze(1)
            loss = self.loss_fn(q, y)
            if margin:
                loss = loss + self.margin_weight * self.margin_loss(q_all, action, expert)
            for p in self.params:  # optimizer.zero_grad(set_to_none=True) without its per-call Python hooks
                p.grad = None
            loss.backward()
        if self.grad_clip > 0:
            grads = [p.grad for p in self.params if p.grad is not None]
            if grads:
                clip_grad_norm(grads, self.grad_clip)
        if self._optimizer_step.optimizer is not self.optimizer:  # replaced from outside
            self._optimizer_step = OptimizerStep(self.optimizer)
        self._optimizer_step()
        self.updates += 1
        return loss.detach(), q.detach()

    def optimise_many(self, n: int, batch_size: int) -> tuple[torch.Tensor, torch.Tensor]:
        """``n`` gradient steps, each on a fresh uniform mini-batch: the same steps as ``n`` times
        ``optimise(sample(batch_size))``. The target network cannot change between them, so the
        batches are drawn together (the replay's ``sample_many`` keeps the sampler's sequence) and
        their target Q values come from one forward pass over a chunk of them (with Double DQN the
        online argmax still follows each step's weights). Returns the detached (sum of losses, sum
        of mean Qs)."""
        sample_many = getattr(self.replay, "sample_many", None)
        numel = max(1, math.prod(self.replay.obs_shape))
        max_rows = min(CHUNK_ROWS, CHUNK_ELEMENTS // (2 * numel))
        chunk = max(1, min(n, max_rows // batch_size)) if sample_many else 1
        losses, qs = [], []
        for start in range(0, n, chunk):
            m = min(chunk, n - start)
            # a plain replay samples into kept buffers: the flat steps then keep their views of them
            big = (sample_many(batch_size, m, reuse=True) if type(self.replay) is ReplayBuffer
                   else sample_many(batch_size, m) if sample_many else self.sample(batch_size))
            flat = self._flat_burst(big)
            target_linears = self._plain_target_linears(big) if flat is not None else None
            if target_linears is not None:  # plain targets of a ReLU MLP: on the flat path's own buffers too
                y_all = flat.td_targets(target_linears, big.next_obs.flatten(1), big.reward, big.terminated, big.k,
                                        self.gamma)
                targets = None
            else:
                with torch.no_grad():
                    q_next = self.target(big.next_obs)
                masks = self.next_masks(big.next_obs, big.next_mask)
                y_all = None if self.double_dqn else self.td_target(big.reward, big.next_obs, big.terminated,
                                                                      big.k, q_next, masks)

                def targets(j, big=big, q_next=q_next, masks=masks):  # Double DQN: the weights after step j - 1
                    rows = slice(j * batch_size, (j + 1) * batch_size)
                    return self.td_target(big.reward[rows], big.next_obs[rows], big.terminated[rows], big.k[rows],
                                          q_next[rows], None if masks is None else masks[rows])
            if flat is not None:
                loss_sum, q_sum = flat.steps(big.obs.flatten(1), big.action.long(), y_all, batch_size,
                                             targets if self.double_dqn else None)
                self.updates += m
                losses.append(loss_sum)
                qs.append(q_sum.view(1))
                continue
            for j in range(m):
                rows = slice(j * batch_size, (j + 1) * batch_size)
                y = targets(j) if self.double_dqn else y_all[rows]
                loss, q = self._step(big.obs[rows], big.action[rows], y,
                                     None if big.expert is None else big.expert[rows])
                losses.append(loss)
                qs.append(q)
        # the sum of the n batch means of Q(s, a): all n * batch_size values summed, / batch_size
        if len(losses) == 1 and qs[0].numel() == 1:  # one chunk on the flat path: its sums as they are
            return losses[0], qs[0].view(()) / batch_size
        return torch.stack(losses).sum(), torch.cat(qs).sum() / batch_size

    def _plain_target_linears(self, big: Batch) -> list[nn.Linear] | None:
        """The target network's layers where a chunk's targets need nothing but its forward pass (no
        Double DQN, no action masks, a ReLU MLP target), else None."""
        if self.double_dqn or big.next_mask is not None or self.action_mask is not None or big.k is None:
            return None
        get = getattr(self.target, "relu_linears", None)
        return get() if self.fast_step and get is not None else None

    def _flat_burst(self, big: Batch) -> FlatMLPBurst | None:
        """The flat-buffer steps of a ReLU MLP with fused Adam for this chunk (no margin loss on
        it), or None: the steps go one by one through ``_step``."""
        if not self.flat_burst or (self.margin > 0 and big.expert is not None):
            return None
        linears = self._relu_linears()
        if linears is None:
            return None
        if self._flat is None or self._flat.optimizer is not self.optimizer or self._flat.linears != linears:
            self._flat = FlatMLPBurst(linears, self.optimizer, self.loss_name, self.grad_clip)
        self._flat.grad_clip = self.grad_clip
        return self._flat if self._flat.bind() else None

    @torch.no_grad()
    def update_target(self) -> None:
        """Copy the online weights (and buffers) into the target network."""
        torch._foreach_copy_(self._target_tensors, self._online_tensors)

    def get_state(self, with_replay: bool = False) -> dict:
        """Everything needed to resume learning (optionally the replay contents)."""
        state = {"network": self.network.state_dict(), "target": self.target.state_dict(),
                 "optimizer": self.optimizer.state_dict(), "updates": self.updates}
        if with_replay:
            state["replay"] = self.replay.state_dict()
        return state

    def set_state(self, state: dict) -> None:
        self.network.load_state_dict(state["network"])
        self.target.load_state_dict(state["target"])
        if "optimizer" in state:
            self.optimizer.load_state_dict(state["optimizer"])
        self.updates = int(state.get("updates", 0))
        if "replay" in state:
            self.replay.load_state_dict(state["replay"])
