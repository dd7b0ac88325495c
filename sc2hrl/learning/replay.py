"""Replay buffers preallocated at their capacity.

Observations are stored in a configurable dtype (``uint8`` for screens: 4x smaller than
float32); they are cast to float32 on sampling. Transitions carry ``k``, the number of env
steps they span (1 for primitive actions, the skill length for skill transitions), so the
same buffer serves one-step DQN and the SMDP ``gamma**k`` target. A transition may also carry the
mask of the actions allowed in its next state (``next_mask``: the options whose initiation set
holds there), so that the target maximises only over what could really be chosen, and whether a
scripted expert chose its action (``expert``: the demonstrations a large-margin loss imitates).
With ``keep_expert`` the demonstrations written first (the supervised episodes) are never
overwritten: the FIFO then cycles over the slots after them, as DQfD keeps its demonstration data
for the whole run (Hester et al. 2018), instead of evicting them once ``capacity`` newer
transitions arrived; ``expert_fraction`` then draws that share of every mini-batch from them
(Ape-X DQfD's fixed demonstration ratio, Pohlen et al. 2018) instead of their share of the buffer.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import torch

FIELDS = ("obs", "next_obs", "action", "reward", "terminated", "k")
DTYPES = {"float32": torch.float32, "float16": torch.float16, "uint8": torch.uint8, "int8": torch.int8}


class Batch(NamedTuple):
    """A sampled mini-batch (all tensors on the buffer's device)."""

    obs: torch.Tensor
    action: torch.Tensor
    reward: torch.Tensor
    next_obs: torch.Tensor
    terminated: torch.Tensor
    k: torch.Tensor
    next_mask: torch.Tensor | None = None  # bool (batch, n_actions): allowed in s' (None: all)
    expert: torch.Tensor | None = None  # bool (batch,): the action was a scripted expert's (None: none)


def mark_experts(marks: torch.Tensor | None, capacity: int, slots, n: int, expert,
                 device: torch.device) -> torch.Tensor | None:
    """The expert marks after writing ``n`` transitions into ``slots``: allocated (all False) by
    the first write with ``expert`` set; once allocated, ``expert=None`` writes False."""
    if expert is not None and marks is None:
        marks = torch.zeros(capacity, dtype=torch.bool, device=device)
    if marks is not None:
        flags = np.broadcast_to(np.asarray(False if expert is None else expert, bool), (n,)).copy()
        marks[slots] = torch.as_tensor(flags, device=device)
    return marks


def storage_dtype(name: str) -> torch.dtype:
    """The torch dtype for a config string (``float32``, ``float16``, ``uint8``, ``int8``)."""
    if name not in DTYPES:
        raise ValueError(f"replay.obs_dtype: unknown dtype {name!r}, choose one of {sorted(DTYPES)}")
    return DTYPES[name]


def transition_bytes(obs_shape: Sequence[int], obs_dtype: str) -> int:
    """Bytes one stored transition costs: two observations plus action, reward, done and k."""
    frame = int(np.prod(obs_shape)) * torch.empty((), dtype=storage_dtype(obs_dtype)).element_size()
    return 2 * frame + 8 + 4 + 4 + 4


def available_memory(device: str | torch.device = "cpu") -> int | None:
    """Free memory in bytes on ``device`` (None where it cannot be read)."""
    device = torch.device(device)
    if device.type == "cuda":
        return int(torch.cuda.mem_get_info(device)[0])
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


def check_fits(capacity: int, obs_shape: Sequence[int], obs_dtype: str, device: str | torch.device = "cpu",
               fraction: float = 0.9, need: int | None = None) -> int:
    """Refuse, before allocating, a replay that would not fit in ``fraction`` of free memory.

    ``need`` is the replay's size in bytes (default: ``capacity`` plain transitions); returns it."""
    need = int(capacity) * transition_bytes(obs_shape, obs_dtype) if need is None else int(need)
    free = available_memory(device)
    if free is not None and need > fraction * free:
        raise MemoryError(f"replay.capacity={capacity} needs {need / 2**30:.1f} GiB for {obs_dtype} "
                          f"observations of shape {tuple(obs_shape)}, but only {free / 2**30:.1f} GiB is free "
                          "on " + str(device) + ": lower the capacity or use replay.obs_dtype=uint8")
    return need


class ReplayBuffer:
    """Uniform replay of ``(s, a, R, s', terminated, k)`` in preallocated tensors.

    ``terminated`` means a true end of the MDP (no bootstrap); a time-limit truncation is
    stored as not terminated, so its target still bootstraps from ``s'``.
    """

    def __init__(self, capacity: int, obs_shape: Sequence[int], obs_dtype: str = "float32",
                 device: str | torch.device = "cpu", seed: int = 0, streams: int = 1, lookback: int = 1,
                 keep_expert: bool = False, expert_fraction: float | None = None):
        # streams, lookback: the common replay constructor (FrameReplayBuffer lays frames out per
        # stream); a buffer that stores whole transitions needs neither
        if capacity <= 0:
            raise ValueError(f"replay.capacity must be > 0, got {capacity}")
        if expert_fraction is not None and not (keep_expert and 0.0 <= expert_fraction <= 1.0):
            raise ValueError(f"replay.expert_fraction needs replay.keep_expert=true and a value in [0, 1], "
                             f"got {expert_fraction} with keep_expert={keep_expert}")
        self.capacity = int(capacity)
        self.keep_expert = bool(keep_expert)
        self.expert_fraction = expert_fraction
        # slots [0, floor) hold the kept demonstrations: the expert transitions written before the
        # first other one (sealed then); the FIFO cycles over [floor, capacity)
        self.floor, self.sealed = 0, False
        self.obs_shape = tuple(obs_shape)
        self.device = torch.device(device)
        dt = storage_dtype(obs_dtype)
        check_fits(self.capacity, self.obs_shape, obs_dtype, self.device)
        self.obs = torch.zeros((self.capacity, *self.obs_shape), dtype=dt, device=self.device)
        self.next_obs = torch.zeros_like(self.obs)
        self.action = torch.zeros(self.capacity, dtype=torch.int64, device=self.device)
        self.reward = torch.zeros(self.capacity, dtype=torch.float32, device=self.device)
        self.terminated = torch.zeros(self.capacity, dtype=torch.float32, device=self.device)
        self.k = torch.ones(self.capacity, dtype=torch.float32, device=self.device)
        self.next_mask: torch.Tensor | None = None  # allocated by the first add with a mask
        self.expert: torch.Tensor | None = None  # allocated by the first add_batch with expert flags
        self.pos = 0
        self.size = 0
        self.generator = torch.Generator(device=self.device)
        self.generator.manual_seed(int(seed))
        self._reused: dict = {}  # sample_many(reuse=True)'s buffers: rows -> {id(field): (field, buffer)}
        # numpy views of CPU storage (same memory): cheaper writes of a few rows than torch indexing
        self._host = tuple(getattr(self, f).numpy() for f in FIELDS) if self.device.type == "cpu" else None

    def __len__(self) -> int:
        return self.size

    def nbytes(self) -> int:
        """Bytes held by the preallocated storage."""
        tensors = [self.obs, self.next_obs, self.action, self.reward, self.terminated, self.k, self.next_mask,
                   self.expert]
        return sum(t.element_size() * t.nelement() for t in tensors if t is not None)

    def add(self, obs, action: int, reward: float, next_obs, terminated: bool, k: int = 1,
            stream: int = 0, next_mask=None, expert: bool | None = None) -> None:
        """Store one transition, overwriting the oldest once full (``stream`` is not needed here;
        ``next_mask``: bool (n_actions,), the actions allowed in ``next_obs``; once one transition
        has a mask, those stored without one allow every action; ``expert`` as for
        :meth:`add_batch`)."""
        i = self.pos
        self._keep(1, expert)
        if next_mask is not None:
            next_mask = torch.as_tensor(np.asarray(next_mask, bool), device=self.device)
            if self.next_mask is None:
                self.next_mask = torch.ones((self.capacity, len(next_mask)), dtype=torch.bool, device=self.device)
            self.next_mask[i] = next_mask
        elif self.next_mask is not None:
            self.next_mask[i] = True
        self.expert = mark_experts(self.expert, self.capacity, [i], 1, expert, self.device)
        if self._host is not None:
            for view, value in zip(self._host, (obs, next_obs, action, reward, terminated, k)):
                view[i] = value
        else:
            self.obs[i] = torch.as_tensor(np.asarray(obs), device=self.device)
            self.next_obs[i] = torch.as_tensor(np.asarray(next_obs), device=self.device)
            self.action[i] = int(action)
            self.reward[i] = float(reward)
            self.terminated[i] = float(terminated)
            self.k[i] = float(k)
        self.pos = i + 1 if i + 1 < self.capacity else self.floor
        self.size = min(self.size + 1, self.capacity)

    def add_batch(self, obs, action, reward, next_obs, terminated, k=None, streams=None, expert=None) -> None:
        """Store ``n`` transitions at once (one write per field, wrapping around); ``expert``: bool
        (n,) or one bool, whether a scripted expert chose the actions (once set, None means no)."""
        n = len(action)
        start = self.pos
        if n - self._keep(n, expert) > self.capacity - self.floor:
            raise ValueError(f"cannot add {n} transitions to a replay of capacity {self.capacity}"
                             + (f" ({self.floor} kept demonstrations)" if self.floor else ""))
        # storage slots, wrapped past the kept demonstrations (a slice where nothing wraps), and the
        # same as a torch index
        wraps = start + n > self.capacity
        slots = self._slot(np.arange(start, start + n)) if wraps else slice(start, start + n)
        idx = torch.as_tensor(slots, device=self.device) if wraps else slots
        values = (obs, next_obs, action, reward, terminated, 1.0 if k is None else k)
        if self._host is not None:  # CPU storage: numpy writes into the tensors' memory, no torch dispatch
            for view, value in zip(self._host, values):
                view[slots] = value
        else:
            for field, value in zip(FIELDS, values):
                t = getattr(self, field)
                t[idx] = torch.as_tensor(np.asarray(value), device=self.device).to(t.dtype)
        if self.next_mask is not None:  # transitions of a plain batch allow every action
            self.next_mask[idx] = True
        self.expert = mark_experts(self.expert, self.capacity, slots, n, expert, self.device)
        end = start + n
        self.pos = end if end < self.capacity else int(self._wrap(end))
        self.size = min(self.size + n, self.capacity)

    def _slot(self, ring):
        """The storage slot of write position ``ring`` (an int or an array): itself below ``capacity``,
        past it wrapped to ``floor``, the first slot after the kept demonstrations."""
        return np.where(ring < self.capacity, ring, self._wrap(ring))

    def _wrap(self, ring):
        """``ring`` taken modulo the FIFO's slots ``[floor, capacity)``."""
        return self.floor + (ring - self.floor) % (self.capacity - self.floor)

    def _keep(self, n: int, expert) -> int:
        """Before writing ``n`` transitions at ``pos``: with ``keep_expert``, the leading expert rows
        of an unsealed buffer join the kept demonstrations and the first other row seals them (until
        then nothing has wrapped: ``pos == size``). Returns how many rows were kept."""
        if not self.keep_expert or self.sealed:
            return 0
        flags = np.broadcast_to(np.asarray(False if expert is None else expert, bool), (n,))
        lead = n if flags.all() else int(np.argmin(flags))
        if self.size + lead > self.capacity or (lead < n and self.size + lead >= self.capacity):
            raise ValueError(f"replay.keep_expert: the demonstrations fill the whole replay (capacity "
                             f"{self.capacity}): raise replay.capacity or supervise fewer episodes")
        if lead < n:
            self.floor, self.sealed = self.size + lead, True
        return lead

    def gather(self, idx: torch.Tensor) -> Batch:
        """The transitions at positions ``idx`` (0 = the oldest stored one; the kept demonstrations
        are the oldest), observations as float32."""
        idx = torch.as_tensor(idx, device=self.device)
        ring = self.size - self.floor  # transitions in the FIFO after the kept demonstrations
        i = torch.where(idx < self.floor, idx, self._wrap(idx - self.floor + self.pos - ring))
        return Batch(self.obs[i].float(), self.action[i], self.reward[i], self.next_obs[i].float(),
                     self.terminated[i], self.k[i], None if self.next_mask is None else self.next_mask[i],
                     None if self.expert is None else self.expert[i])

    def sample(self, batch_size: int) -> Batch:
        """A uniform mini-batch (with replacement), observations as float32; with ``expert_fraction``
        (once the kept demonstrations are sealed) that share of it uniform over them, the rest
        uniform over the learner's own transitions."""
        return self.sample_many(batch_size, 1)

    def sample_many(self, batch_size: int, n: int, reuse: bool = False) -> Batch:
        """``n`` mini-batches stacked along dim 0 (rows ``j * batch_size ...`` are batch ``j``): the
        same transitions and generator state as ``n`` successive :meth:`sample` calls. ``reuse``: into
        buffers kept per batch shape, so the Batch holds the same tensors at every call (a caller can
        keep views of them) and stays valid only until the next ``reuse`` call."""
        if self.size == 0:
            raise RuntimeError("cannot sample from an empty replay buffer")
        if self.expert_fraction is None or not self.sealed or self.floor == 0:  # sealed: own rows exist
            idx = torch.randint(0, self.size, (n * batch_size,), generator=self.generator, device=self.device)
        else:
            m, g, dev = round(self.expert_fraction * batch_size), self.generator, self.device
            idx = torch.cat([part for _ in range(n)  # batch by batch, as n sample calls draw them
                             for part in (torch.randint(0, self.floor, (m,), generator=g, device=dev),
                                          torch.randint(self.floor, self.size, (batch_size - m,), generator=g,
                                                        device=dev))])
        kept = self._reused.setdefault(len(idx), {}) if reuse else None

        def rows(t):  # index_select: the same rows as t[idx], in a third of the time on a CPU
            if t is None:
                return None
            if kept is None:
                return t.index_select(0, idx)
            out = kept.get(id(t))  # with reuse: into this field's kept buffer
            if out is None or out[0] is not t:
                out = kept[id(t)] = (t, torch.empty((len(idx), *t.shape[1:]), dtype=t.dtype, device=t.device))
            return torch.index_select(t, 0, idx, out=out[1])
        return Batch(rows(self.obs).float(), rows(self.action), rows(self.reward), rows(self.next_obs).float(),
                     rows(self.terminated), rows(self.k), rows(self.next_mask), rows(self.expert))

    def state_dict(self) -> dict:
        """The filled part of the buffer and its cursor (for resumable checkpoints)."""
        n = self.size
        state = {"obs": self.obs[:n].clone(), "next_obs": self.next_obs[:n].clone(),
                 "action": self.action[:n].clone(), "reward": self.reward[:n].clone(),
                 "terminated": self.terminated[:n].clone(), "k": self.k[:n].clone(),
                 "pos": self.pos, "size": n, "generator": self.generator.get_state(),
                 "floor": self.floor, "sealed": self.sealed}
        if self.next_mask is not None:
            state["next_mask"] = self.next_mask[:n].clone()
        if self.expert is not None:
            state["expert"] = self.expert[:n].clone()
        return state

    def load_state_dict(self, state: dict) -> None:
        n = int(state["size"])
        if n > self.capacity:
            raise ValueError(f"checkpointed replay holds {n} transitions, capacity is {self.capacity}")
        for name in ("obs", "next_obs", "action", "reward", "terminated", "k"):
            getattr(self, name)[:n] = state[name].to(self.device)
        if "next_mask" in state:
            mask = state["next_mask"].to(self.device)
            self.next_mask = torch.ones((self.capacity, mask.shape[1]), dtype=torch.bool, device=self.device)
            self.next_mask[:n] = mask
        else:
            self.next_mask = None
        self.expert = None
        if "expert" in state:
            self.expert = torch.zeros(self.capacity, dtype=torch.bool, device=self.device)
            self.expert[:n] = state["expert"].to(self.device)
        self.pos, self.size = int(state["pos"]), n
        self.floor, self.sealed = int(state.get("floor", 0)), bool(state.get("sealed", False))
        self.generator.set_state(state["generator"])
