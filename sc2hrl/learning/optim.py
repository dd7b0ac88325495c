"""The optimiser side of a gradient step, with the per-call Python overhead taken out.

A DQN step on a small MLP is a few hundred microseconds of arithmetic; ``Optimizer.step``'s
wrapper (profiler record, hooks, grouping by device and dtype) and ``clip_grad_norm_``'s grouping
add a third on top on a CPU (``benchmarks/update_step.py``). These helpers run the same kernels
with the same arguments, so the numbers are the same, and fall back to the plain calls wherever
a condition they rely on does not hold.
"""

from __future__ import annotations

from collections.abc import Callable

import torch
from torch.optim import optimizer as _optimizer


def make_optimizer(optimizer: Callable, params: list[torch.Tensor]) -> torch.optim.Optimizer:
    """``optimizer(params)``; a ``fused=True`` partial the installed torch cannot fuse on this device
    (CPU needs torch >= 2.4) falls back to the multi-tensor ``foreach`` update, the same algorithm."""
    try:
        return optimizer(params)
    except (RuntimeError, ValueError, TypeError):
        if not getattr(optimizer, "keywords", {}).get("fused"):
            raise
        return optimizer(params, fused=False, foreach=True)


def clip_grad_norm(grads: list[torch.Tensor], max_norm: float) -> None:
    """``nn.utils.clip_grad_norm_`` (L2, foreach) without its per-call grouping by device and dtype:
    the same ops, so the same numbers, in five tensor calls (grads on one device, one dtype)."""
    norms = torch._foreach_norm(grads)
    total = torch.linalg.vector_norm(torch.stack(norms))
    torch._foreach_mul_(grads, torch.clamp(max_norm / (total + 1e-6), max=1.0))


def plain_fused_adam_group(opt: torch.optim.Optimizer) -> dict | None:
    """The one parameter group of a fused ``torch.optim.Adam`` whose step is nothing but its kernel
    (no step hooks, no LR scheduler patching ``step``, no amsgrad / capturable / differentiable /
    decoupled weight decay, float ``lr`` and betas), else None: where calling ``torch._fused_adam_``
    directly takes the very step ``opt.step()`` would."""
    if (type(opt) is not torch.optim.Adam or not hasattr(torch, "_fused_adam_") or len(opt.param_groups) != 1
            or "step" in vars(opt) or opt._optimizer_step_pre_hooks or opt._optimizer_step_post_hooks
            or _optimizer._global_optimizer_pre_hooks or _optimizer._global_optimizer_post_hooks):
        return None
    group = opt.param_groups[0]
    if (not group.get("fused") or group.get("amsgrad") or group.get("capturable") or group.get("differentiable")
            or group.get("decoupled_weight_decay") or isinstance(group["lr"], torch.Tensor)
            or any(isinstance(b, torch.Tensor) for b in group["betas"])):
        return None
    return group


class OptimizerStep:
    """``optimizer.step()``, or for a fused ``torch.optim.Adam`` its kernel called directly.

    The direct call is what ``Adam.step`` ends in for one parameter group of float-``lr`` Adam on
    one device (``_foreach_add_`` of the step counts, then ``torch._fused_adam_``), minus the
    wrapper. It is used only while nothing could notice the difference: no step hooks, no LR
    scheduler patching ``step``, every parameter's state initialised (the first step goes the
    plain way), no amsgrad / capturable / differentiable / decoupled weight decay. Any failure of
    the private kernel (another torch) turns the direct path off for good.
    """

    def __init__(self, optimizer: torch.optim.Optimizer):
        self.optimizer = optimizer
        self.direct = type(optimizer) is torch.optim.Adam and hasattr(torch, "_fused_adam_")

    def __call__(self) -> None:
        args = self._direct_args() if self.direct else None
        if args is None:
            self.optimizer.step()
            return
        params, grads, exp_avgs, exp_avg_sqs, steps, group = args
        torch._foreach_add_(steps, 1)
        try:
            torch._fused_adam_(params, grads, exp_avgs, exp_avg_sqs, [], steps, amsgrad=False, lr=group["lr"],
                               beta1=group["betas"][0], beta2=group["betas"][1],
                               weight_decay=group["weight_decay"], eps=group["eps"], maximize=group["maximize"],
                               grad_scale=None, found_inf=None)
        except (RuntimeError, TypeError):
            torch._foreach_sub_(steps, 1)
            self.direct = False
            self.optimizer.step()

    def _direct_args(self):
        opt = self.optimizer
        group = plain_fused_adam_group(opt)
        if group is None:
            return None
        params = [p for p in group["params"] if p.grad is not None]
        state = opt.state
        if not params or any(p not in state or p.is_complex() for p in params):
            return None
        states = [state[p] for p in params]
        return (params, [p.grad for p in params], [s["exp_avg"] for s in states],
                [s["exp_avg_sq"] for s in states], [s["step"] for s in states], group)
