"""The DQN policy module: network, target network, optimiser and replay, as in the report.

Its methods are the report's: forward pass, store transition, sample a mini-batch, best
action values of a batch, TD target, optimise on a batch. It knows nothing of envs or Hydra.
"""

from __future__ import annotations

import copy
from collections.abc import Callable

import torch
import torch.nn.functional as F
from torch import nn

from sc2hrl.learning.replay import Batch, ReplayBuffer

LOSSES = {"huber": F.smooth_l1_loss, "mse": F.mse_loss}


class DQNPolicy(nn.Module):
    """Q-learning on a network with a periodically copied target network.

    Args:
        network: the online Q network, ``obs -> (batch, n_actions)``; the target is a copy.
        optimizer: a partial ``params -> torch.optim.Optimizer`` (Hydra ``_partial_: true``).
        replay: the replay buffer transitions are stored in and sampled from.
        gamma: discount; a transition spanning ``k`` steps bootstraps with ``gamma**k``.
        loss: ``huber`` or ``mse`` on the TD error.
        double_dqn: evaluate the online argmax with the target network (van Hasselt 2016).
        grad_clip: max global grad norm (0 disables).
    """

    def __init__(self, network: nn.Module, optimizer: Callable, replay: ReplayBuffer,
                 gamma: float = 0.99, loss: str = "huber", double_dqn: bool = False,
                 grad_clip: float = 10.0):
        super().__init__()
        if loss not in LOSSES:
            raise ValueError(f"agent.loss: unknown loss {loss!r}, choose one of {sorted(LOSSES)}")
        self.network = network
        self.target = copy.deepcopy(network)
        self.target.requires_grad_(False)
        self.target.eval()
        self.optimizer = optimizer(self.network.parameters())
        self.replay = replay
        self.gamma = float(gamma)
        self.loss_name = loss
        self.loss_fn = LOSSES[loss]
        self.double_dqn = bool(double_dqn)
        self.grad_clip = float(grad_clip)
        self.updates = 0

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """Q values of the online network."""
        return self.network(obs)

    def store(self, obs, action: int, reward: float, next_obs, terminated: bool, k: int = 1,
              stream: int = 0) -> None:
        """Store one (possibly k-step) transition of env ``stream`` in the replay."""
        self.replay.add(obs, action, reward, next_obs, terminated, k, stream=stream)

    def sample(self, batch_size: int) -> Batch:
        """A uniform mini-batch from the replay."""
        return self.replay.sample(batch_size)

    @torch.no_grad()
    def best_values(self, next_obs: torch.Tensor) -> torch.Tensor:
        """``max_a' Q_target(s', a')``, or with Double DQN ``Q_target(s', argmax_a' Q(s', a'))``."""
        q_target = self.target(next_obs)
        if self.double_dqn:
            best = self.network(next_obs).argmax(dim=1, keepdim=True)
            return q_target.gather(1, best).squeeze(1)
        return q_target.max(dim=1).values

    @torch.no_grad()
    def td_target(self, reward: torch.Tensor, next_obs: torch.Tensor, terminated: torch.Tensor,
                  k: torch.Tensor | None = None) -> torch.Tensor:
        """``y = R + gamma**k * (1 - terminated) * best_values(s')`` (k = 1 for one-step)."""
        discount = self.gamma if k is None else torch.pow(self.gamma, k)
        return reward + discount * (1.0 - terminated) * self.best_values(next_obs)

    def optimise(self, batch: Batch) -> tuple[torch.Tensor, torch.Tensor]:
        """One gradient step on a batch; returns detached (loss, mean Q) without a host sync."""
        q = self.network(batch.obs).gather(1, batch.action.unsqueeze(1)).squeeze(1)
        y = self.td_target(batch.reward, batch.next_obs, batch.terminated, batch.k)
        loss = self.loss_fn(q, y)
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        if self.grad_clip > 0:
            nn.utils.clip_grad_norm_(self.network.parameters(), self.grad_clip, foreach=True)
        self.optimizer.step()
        self.updates += 1
        return loss.detach(), q.detach().mean()

    def update_target(self) -> None:
        """Copy the online weights into the target network."""
        self.target.load_state_dict(self.network.state_dict())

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
