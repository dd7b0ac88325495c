"""A burst of DQN gradient steps of a ReLU MLP on flat buffers, fused Adam included.

``relu_mlp_q_grads`` writes the backward pass out but still allocates every activation and
gradient, and Adam and the gradient clip then walk the parameters one tensor at a time: on a
CartPole-sized net (``MLP [256, 256]``, batch 64) these per-tensor calls cost more than the three
large matrix products (``benchmarks/update_step.py``). :class:`FlatMLPBurst` puts the MLP's
parameters, their gradients and Adam's two moments each into one flat tensor, the parameters and
the optimiser's state being views of it (the same ``Parameter`` objects, so state dicts,
checkpoints, the target copy and ``MLP.numpy_q`` see no difference), and runs a step as
preallocated matrix products, one norm and one ``torch._fused_adam_`` call (one step count
advanced, the others set to it after the burst). The arithmetic is the package's other path's
(``mm``, ``threshold_backward``, the fused Adam kernel); only the clip's norm is taken over one
vector instead of over per-tensor norms, and on a CPU its coefficient on the host (no multiply
where it is 1), which rounds the last bit differently (``tests/test_flat_step.py``: losses and
weights of 32 steps within 1e-5 of autograd's).

It applies only while nothing could tell: a hook-free float32 ReLU MLP, one parameter group of
fused ``torch.optim.Adam`` without amsgrad / capturable / differentiable / decoupled decay, no
step hooks, every parameter's state initialised with equal step counts. ``bind`` checks that at
each burst and re-flattens where something replaced a tensor (``optimizer.load_state_dict``, a
gradient written by the other path); where it cannot, the caller takes the per-tensor path.
"""

from __future__ import annotations

import torch
from torch import nn

from sc2hrl.learning.optim import plain_fused_adam_group


class FlatMLPBurst:
    """The gradient steps of a ReLU MLP (its ``linears``, input first) with fused Adam
    ``optimizer``, on the TD loss ``loss`` (``huber``: smooth L1 with beta 1, ``mse``) with the
    global gradient norm clipped to ``grad_clip`` (0: no clip)."""

    def __init__(self, linears: list[nn.Linear], optimizer: torch.optim.Optimizer, loss: str, grad_clip: float):
        self.linears = linears
        self.params = [t for lin in linears for t in (lin.weight, lin.bias)]
        self.optimizer = optimizer
        self.loss = loss
        self.grad_clip = float(grad_clip)
        self._ptrs: tuple | None = None  # data pointers of params, grads, moments when last bound
        self._bound: tuple | None = None  # (optimiser state, per parameter (param, its state, m, v, grad, data pointer))
        self._counts: tuple = ()  # (the first step count, the others, the first repeated, a one)
        self._buffers: dict = {}
        self._views_cache: tuple | None = None  # (key, steps' views and buffers, the inputs they view)
        self._targets: dict = {}  # rows -> (key, target layers with output buffers, best, discount, y)

    # ----------------------------------------------------------------- binding
    def _usable(self) -> bool:
        group = plain_fused_adam_group(self.optimizer)
        if group is None or len(group["params"]) != len(self.params) or any(
                a is not b for a, b in zip(group["params"], self.params)):
            return False
        if any(p.dtype != torch.float32 or not p.requires_grad or p._backward_hooks
               or getattr(p, "_post_accumulate_grad_hooks", None) for p in self.params):
            return False
        states = [self.optimizer.state.get(p) for p in self.params]
        if any(not s or "exp_avg" not in s or "exp_avg_sq" not in s or "step" not in s for s in states):
            return False  # the first step initialises the state: it goes the plain way
        first = float(states[0]["step"])
        return all(float(s["step"]) == first for s in states[1:])

    def _current_ptrs(self) -> tuple:
        state = self.optimizer.state
        return tuple((p.data_ptr(), -1 if p.grad is None else p.grad.data_ptr(), state[p]["exp_avg"].data_ptr(),
                      state[p]["exp_avg_sq"].data_ptr()) for p in self.params)

    def _unchanged(self) -> bool:
        """Whether everything the last ``bind`` checked and built still holds, by identity: the same
        optimiser state and parameter list, each parameter's data where it was, its gradient and
        Adam moments the flat views, no hook, the group's plain kernel (the step counts stay equal
        meanwhile: the flat steps set them equal and any other step advances all of them). The
        cheap test of a burst after the first (``bind``'s full one reads every step count back
        from its tensor)."""
        bound = self._bound
        opt = self.optimizer
        if bound is None or opt.state is not bound[0] or plain_fused_adam_group(opt) is None:
            return False
        group_params = opt.param_groups[0]["params"]
        if len(group_params) != len(self.params) or any(a is not b for a, b in zip(group_params, self.params)):
            return False
        state = opt.state
        for p, slot, m, v, grad, ptr in bound[1]:
            if (state.get(p) is not slot or slot.get("exp_avg") is not m or slot.get("exp_avg_sq") is not v
                    or p.grad is not grad or p.data_ptr() != ptr or not p.requires_grad or p._backward_hooks
                    or getattr(p, "_post_accumulate_grad_hooks", None)):
                return False
        return True

    def bind(self) -> bool:
        """Whether the flat path applies now; (re)builds the flat buffers where a tensor moved."""
        if self._ptrs is not None and self._unchanged():
            return True
        self._bound = None
        if not self._usable():
            self._ptrs = None
            return False
        if self._ptrs is not None and self._current_ptrs() == self._ptrs:
            return True
        state = self.optimizer.state
        p0 = self.params[0]
        numel = sum(p.numel() for p in self.params)
        flat = {name: torch.empty(numel, dtype=p0.dtype, device=p0.device) for name in ("param", "grad", "m", "v")}
        offset = 0
        with torch.no_grad():
            for p in self.params:
                n = p.numel()
                views = {name: t[offset:offset + n].view_as(p) for name, t in flat.items()}
                views["param"].copy_(p)
                views["m"].copy_(state[p]["exp_avg"])
                views["v"].copy_(state[p]["exp_avg_sq"])
                views["grad"].zero_()
                p.data = views["param"]
                p.grad = views["grad"]
                state[p]["exp_avg"], state[p]["exp_avg_sq"] = views["m"], views["v"]
                offset += n
        self._flat = flat
        self._buffers, self._views_cache = {}, None
        self._ptrs = self._current_ptrs()
        counts = [state[p]["step"] for p in self.params]
        self._counts = (counts[0], counts[1:], [counts[0]] * (len(counts) - 1),
                        torch.ones((), dtype=counts[0].dtype, device=counts[0].device))
        self._bound = (state, [(p, state[p], state[p]["exp_avg"], state[p]["exp_avg_sq"], p.grad, p.data_ptr())
                               for p in self.params])
        return True

    # ----------------------------------------------------------------- targets
    def td_targets(self, target_linears: list[nn.Linear], next_obs: torch.Tensor, reward: torch.Tensor,
                   terminated: torch.Tensor, k: torch.Tensor, gamma: float) -> torch.Tensor:
        """``R + gamma**k * (1 - terminated) * max_a Q_target(s', a)`` of a sampled chunk, through the
        target network's ``target_linears`` (a ReLU MLP of this one's shape) into buffers made once per
        chunk size: the ops of ``DQNPolicy.td_target`` on the target's forward pass (``addmm`` is what
        ``F.linear`` calls), in the same order, so the same numbers, without the module call and the
        temporaries (``benchmarks/dqn_speed.py``'s profile: a third of a one-step burst's time outside
        its products). Returns a buffer that the next call overwrites."""
        rows = next_obs.shape[0]
        key = (rows, tuple(id(lin) for lin in target_linears),
               tuple(lin.weight.data_ptr() for lin in target_linears))
        got = self._targets.get(rows)
        if got is None or got[0] != key:
            kw = {"dtype": next_obs.dtype, "device": next_obs.device}
            layers = [(lin.bias, lin.weight.t(), torch.empty(rows, lin.out_features, **kw), i < len(target_linears) - 1)
                      for i, lin in enumerate(target_linears)]
            got = self._targets[rows] = (key, layers, torch.empty(rows, **kw), torch.empty(rows, **kw),
                                         torch.empty(rows, **kw))
        _, layers, best, discount, y = got
        with torch.no_grad():
            act = next_obs
            for bias, weight_t, out, relu in layers:
                torch.addmm(bias, act, weight_t, out=out)
                if relu:
                    out.clamp_(min=0.0)
                act = out
            torch.amax(act, 1, out=best)
            torch.pow(gamma, k, out=discount)
            discount.mul_(torch.mul(terminated, -1.0, out=y).add_(1.0))  # 1 - terminated, exactly
            discount.mul_(best)
            torch.add(reward, discount, out=y)
        return y

    # ----------------------------------------------------------------- steps
    def _scratch(self, batch: int) -> dict:
        """Activations and gradients of a batch and each layer's arguments to the step's calls,
        made once per batch size and binding (``bind`` drops them), with the transposed views the
        backward pass reads (a per-step ``.t()`` costs as much as a small product).

        ``forward``, input first: (bias, weight^T, output, whether a ReLU follows). ``backward``,
        output first: (gradient, its transpose, the layer's input and its transpose (None: the
        step's observations), transposed weight-gradient buffer (None: not transposed) and its
        transpose, weight gradient, bias gradient, weight, input-gradient buffer, the input's ReLU
        gradient buffer)."""
        if batch not in self._buffers:
            p0 = self.params[0]
            kw = {"dtype": p0.dtype, "device": p0.device}
            lins = self.linears
            h = [torch.empty(batch, lin.out_features, **kw) for lin in lins]  # post-ReLU; the last: Q(s, .)
            g = [torch.empty(batch, lin.out_features, **kw) for lin in lins[:-1]] + [h[-1]]  # dLoss/d(pre-ReLU)
            # the weight gradient of a layer narrower at its input, computed transposed (autograd's order)
            wt = [torch.empty(lin.in_features, lin.out_features, **kw) if lin.in_features < lin.out_features
                  else None for lin in lins]
            dh = [None] + [torch.empty(batch, lin.in_features, **kw) for lin in lins[1:]]
            forward = [(lin.bias, lin.weight.t(), h[i], i < len(lins) - 1) for i, lin in enumerate(lins)]
            backward = [(g[i], g[i].t(), None if i == 0 else h[i - 1], None if i == 0 else h[i - 1].t(), wt[i],
                         None if wt[i] is None else wt[i].t(), lins[i].weight.grad, lins[i].bias.grad, lins[i].weight,
                         dh[i], None if i == 0 else g[i - 1])
                        for i in range(len(lins) - 1, -1, -1)]
            self._buffers[batch] = {"q_all": h[-1], "dq": torch.empty(batch, 1, **kw), "forward": forward,
                                    "backward": backward}
        return self._buffers[batch]

    def _views(self, obs: torch.Tensor, action: torch.Tensor, y: torch.Tensor | None, m: int, batch: int,
               buf: dict) -> tuple:
        """Each step's rows of a burst's inputs as views, and its output buffers: (observations,
        their transposes, actions, Q(s, a) rows, TD errors, targets (None: given per step), the
        one-hot buffer and its per-step views, the actions as (m, batch, 1), Q(s, a), TD errors).
        Made again only when an input is not the same memory as at the last call (a slice per step
        and tensor costs more than its use; a replay sampling into kept buffers hands the same
        tensors every time). The cache holds the inputs, so equal data pointers mean the same memory."""
        inputs = (obs, action) if y is None else (obs, action, y)
        key = (tuple((t.data_ptr(), t.shape, t.stride(), t.dtype) for t in inputs), y is None, m, batch, id(buf))
        got = self._views_cache
        if got is not None and got[0] == key:
            return got[1]
        q_taken = torch.empty(m, batch, 1, dtype=obs.dtype, device=obs.device)
        diffs = torch.empty_like(q_taken)
        xs, xs_t = obs.view(m, batch, -1).unbind(0), obs.view(m, batch, -1).transpose(1, 2).unbind(0)
        idx, qs, ds = (t.view(m, batch, 1).unbind(0) for t in (action, q_taken, diffs))
        ys = None if y is None else y.view(m, batch, 1).unbind(0)
        onehot_all = torch.zeros(m, batch, buf["q_all"].shape[1], dtype=obs.dtype, device=obs.device)
        views = (xs, xs_t, idx, qs, ds, ys, onehot_all, onehot_all.unbind(0), action.view(m, batch, 1), q_taken,
                 diffs)
        self._views_cache = (key, views, inputs, buf)
        return views

    def steps(self, obs: torch.Tensor, action: torch.Tensor, y: torch.Tensor | None, batch: int,
              targets=None) -> tuple[torch.Tensor, torch.Tensor]:
        """``len(obs) // batch`` gradient steps, step ``j`` on rows ``j * batch ...`` of ``obs``
        (flattened to (rows, features)), ``action`` (int64) and ``y`` (the TD targets), or, where
        ``targets`` is given, ``targets(j)`` (the targets of step ``j``, computed after step
        ``j - 1``: Double DQN's online argmax). Returns the detached (sum of the steps' losses, sum
        of their Q(s, a) rows)."""
        m = obs.shape[0] // batch
        buf = self._scratch(batch)
        xs, xs_t, idx, qs, ds, ys, onehot_all, onehot, action_v, q_taken, diffs = self._views(
            obs, action, None if targets is not None else y, m, batch, buf)
        group = self.optimizer.param_groups[0]
        count, others, repeated, one = self._counts  # the step counts bound with the flat buffers
        adam = dict(amsgrad=False, lr=group["lr"], beta1=group["betas"][0], beta2=group["betas"][1],
                    weight_decay=group["weight_decay"], eps=group["eps"], maximize=group["maximize"],
                    grad_scale=None, found_inf=None)
        flat = self._flat
        flat_param, flat_grad, flat_m, flat_v = [flat["param"]], flat["grad"], [flat["m"]], [flat["v"]]
        clip, on_cpu, huber = self.grad_clip, obs.device.type == "cpu", self.loss == "huber"
        scale = (1.0 if huber else 2.0) / batch
        q_all, dq, forward, backward = buf["q_all"], buf["dq"], buf["forward"], buf["backward"]
        # each step's taken actions, times the loss's 1 / batch (2 / batch for mse)
        onehot_all.zero_().scatter_(2, action_v, scale)
        addmm, mm, tsum, thr = torch.addmm, torch.mm, torch.sum, torch.ops.aten.threshold_backward.grad_input
        with torch.no_grad():
            for j in range(m):
                x = xs[j]
                act = x
                for bias, weight_t, out, relu in forward:
                    addmm(bias, act, weight_t, out=out)
                    if relu:
                        out.clamp_(min=0.0)
                    act = out
                torch.gather(q_all, 1, idx[j], out=qs[j])
                torch.sub(qs[j], ys[j] if ys is not None else targets(j).view(batch, 1), out=ds[j])
                # dLoss/dQ(s, .), over the spent Q buffer: the loss's derivative in the taken action's column
                torch.mul(onehot[j], torch.clamp(ds[j], -1.0, 1.0, out=dq) if huber else ds[j], out=q_all)
                for grad, grad_t, inp, inp_t, wt, wt_t, w_grad, b_grad, weight, d_in, g_in in backward:
                    if inp is None:
                        inp, inp_t = x, xs_t[j]
                    if wt is not None:
                        mm(inp_t, grad, out=wt)
                        w_grad.copy_(wt_t)
                    else:
                        mm(grad_t, inp, out=w_grad)
                    tsum(grad, 0, out=b_grad)
                    if d_in is not None:  # through the ReLU that produced this layer's input
                        mm(grad, weight, out=d_in)
                        thr(d_in, inp, 0, grad_input=g_in)
                if clip > 0:
                    norm = torch.linalg.vector_norm(flat_grad)
                    if on_cpu:  # the coefficient on the host (no device to wait for): no multiply where it is 1
                        coef = clip / (float(norm) + 1e-6)
                        if coef < 1.0:
                            flat_grad.mul_(coef)
                    else:
                        flat_grad.mul_(torch.clamp(clip / (norm + 1e-6), max=1.0))
                count.add_(one)  # the other parameters' counts are set to it after the burst
                torch._fused_adam_(flat_param, [flat_grad], flat_m, flat_v, [], [count], **adam)
            if others:
                torch._foreach_copy_(others, repeated)
            if huber:  # smooth L1: c * (d - c / 2) with c = clamp(d, -1, 1)
                c = diffs.clamp(-1.0, 1.0)
                per_row = c * (diffs - 0.5 * c)
            else:
                per_row = diffs * diffs
        return per_row.mean(dim=(1, 2)).sum(), q_taken.sum()
