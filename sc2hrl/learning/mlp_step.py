"""The DQN gradient step of a ReLU MLP with its backward pass written out.

On a CartPole-sized net (``MLP [256, 256]``, batch 64) a gradient step is about 0.5 ms of matrix
products; autograd's graph building and engine add a good part of that again on a CPU
(``benchmarks/update_step.py``). ``relu_mlp_q_grads`` computes the same gradients with the same
kernels autograd calls (``mm`` for the weight and input gradients, ``sum`` for the biases,
``threshold_backward`` for ReLU), so they match autograd's up to float rounding (the tests compare
losses and weights over 40 steps within 1e-5), and sets ``param.grad``. It covers the TD loss on ``Q(s, a)`` only; anything else (another network, the
margin loss) goes through autograd.
"""

from __future__ import annotations

import torch
from torch import nn

LOSS_NAMES = ("huber", "mse")


@torch.no_grad()
def relu_mlp_q_grads(linears: list[nn.Linear], obs: torch.Tensor, action: torch.Tensor, y: torch.Tensor,
                     loss: str) -> tuple[torch.Tensor, torch.Tensor]:
    """Gradients of ``loss(Q(obs)[action], y)`` (mean over the batch; ``huber`` is
    ``F.smooth_l1_loss`` with beta 1, ``mse`` is ``F.mse_loss``) for the MLP
    ``Flatten, (linears[i], ReLU)*, linears[-1]``, written into each parameter's ``.grad``.
    Returns the detached loss and ``Q(s, a)``."""
    n = obs.shape[0]
    acts = [obs.flatten(1)]
    for lin in linears[:-1]:
        acts.append(torch.relu(torch.addmm(lin.bias, acts[-1], lin.weight.t())))
    last = linears[-1]
    q_all = torch.addmm(last.bias, acts[-1], last.weight.t())
    index = action.unsqueeze(1)
    q = q_all.gather(1, index).squeeze(1)
    diff = q - y
    if loss == "huber":
        a = diff.abs()
        value = torch.where(a < 1.0, 0.5 * diff * diff, a - 0.5).mean()
        dq = diff.clamp(-1.0, 1.0) / n
    elif loss == "mse":
        value = (diff * diff).mean()
        dq = diff * (2.0 / n)
    else:
        raise ValueError(f"relu_mlp_q_grads: unknown loss {loss!r}, choose one of {LOSS_NAMES}")
    grad = torch.zeros_like(q_all).scatter_(1, index, dq.unsqueeze(1))
    for i in range(len(linears) - 1, -1, -1):
        lin = linears[i]
        if i < len(linears) - 1:  # through the ReLU that produced acts[i + 1]
            grad = torch.ops.aten.threshold_backward(grad, acts[i + 1], 0)
        if lin.in_features < lin.out_features:
            # autograd's order (input^T grad, then transposed): far faster for a narrow input layer
            lin.weight.grad = acts[i].t().mm(grad).t().contiguous()
        else:
            lin.weight.grad = grad.t().mm(acts[i])
        lin.bias.grad = grad.sum(0)
        if i > 0:
            grad = grad.mm(lin.weight)
    return value, q
