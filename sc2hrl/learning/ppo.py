"""PPO's learning rule (Schulman et al. 2017), no env or Hydra knowledge: GAE(lambda) advantages
and the clipped surrogate loss with its value and entropy terms (as CleanRL's ``ppo.py``)."""

from __future__ import annotations

import torch


@torch.no_grad()
def gae(rewards: torch.Tensor, values: torch.Tensor, next_values: torch.Tensor, terminated: torch.Tensor,
        truncated: torch.Tensor, gamma: float, lam: float) -> tuple[torch.Tensor, torch.Tensor]:
    """Generalised advantage estimates of a rollout of ``T`` steps of ``N`` envs (tensors ``(T, N)``).

    ``next_values[t]`` is ``V(s_{t+1})`` of the state the env reached after step ``t`` (the final
    state of an episode that ended there, not the next episode's first). A terminated step does
    not bootstrap; a truncated one (time limit) does; either ends the recursion, so an advantage
    never reaches into the next episode::

        delta_t = r_t + gamma * (1 - terminated_t) * V(s_{t+1}) - V(s_t)
        A_t     = delta_t + gamma * lam * (1 - done_t) * A_{t+1},   done = terminated or truncated

    Returns (advantages, returns = advantages + values).
    """
    not_terminal = 1.0 - terminated.float()
    cont = 1.0 - torch.logical_or(terminated.bool(), truncated.bool()).float()
    deltas = rewards + gamma * not_terminal * next_values - values
    advantages = torch.zeros_like(values)
    running = torch.zeros_like(values[0])
    for t in range(values.shape[0] - 1, -1, -1):
        running = deltas[t] + gamma * lam * cont[t] * running
        advantages[t] = running
    return advantages, advantages + values


def clipped_loss(new_logprob: torch.Tensor, old_logprob: torch.Tensor, advantages: torch.Tensor,
                 new_values: torch.Tensor, old_values: torch.Tensor, returns: torch.Tensor, entropy: torch.Tensor,
                 clip: float = 0.2, value_coef: float = 0.5, entropy_coef: float = 0.01,
                 clip_value: bool = True) -> tuple[torch.Tensor, dict[str, torch.Tensor]]:
    """PPO's loss on one minibatch: ``policy + value_coef * value - entropy_coef * entropy``.

    policy: ``mean(max(-A r, -A clip(r, 1 - clip, 1 + clip)))`` with ``r = exp(new - old logprob)``;
    value: ``0.5 * mean((V - R)^2)``, with ``clip_value`` the larger of that and the error of
    ``V_old + clip(V - V_old, -clip, clip)``. Stats (detached): the three terms, the approximate
    KL ``mean((r - 1) - log r)`` and the fraction of clipped ratios.
    """
    log_ratio = new_logprob - old_logprob
    ratio = log_ratio.exp()
    policy = torch.max(-advantages * ratio, -advantages * ratio.clamp(1.0 - clip, 1.0 + clip)).mean()
    if clip_value:
        clipped = old_values + (new_values - old_values).clamp(-clip, clip)
        value = 0.5 * torch.max((new_values - returns) ** 2, (clipped - returns) ** 2).mean()
    else:
        value = 0.5 * ((new_values - returns) ** 2).mean()
    ent = entropy.mean()
    loss = policy + value_coef * value - entropy_coef * ent
    with torch.no_grad():
        stats = {"policy_loss": policy.detach(), "value_loss": value.detach(), "entropy": ent.detach(),
                 "approx_kl": ((ratio - 1.0) - log_ratio).mean(),
                 "clip_fraction": ((ratio - 1.0).abs() > clip).float().mean()}
    return loss, stats


def explained_variance(predicted: torch.Tensor, target: torch.Tensor) -> float:
    """``1 - Var(target - predicted) / Var(target)`` (NaN when the target is constant)."""
    var = target.var()
    return float("nan") if var.item() == 0 else float(1.0 - (target - predicted).var() / var)
