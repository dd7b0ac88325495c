"""A replay that stores each observation frame once (for screens).

A plain :class:`~sc2hrl.learning.replay.ReplayBuffer` keeps ``s`` and ``s'`` of every
transition: two frames each. In a stream of one-step transitions ``s'`` of one transition is
``s`` of the stream's next one, so here both point into one ring of frames and a steady stream
costs one frame per transition. An extra frame is written only where the next transition's ``s``
is not this one's ``s'``: after a reset (episode end or truncation: the loop resets the env and
the new episode starts from a fresh observation) or at a stream's first transition.

Which frame to share is decided by content, never by position: each stream remembers its last
``2 * lookback`` written frames (a host copy, in the storage dtype) and a new ``s`` (or ``s'``)
that equals one of them is not written again. Sharing equal bytes is always correct, so a reset whose
first observation happens to equal the last one is fine, and n-step transitions (whose ``s`` is
the ``s'`` of the stream's transition ``n`` earlier) share with ``lookback = n``.

Invariant (why a sampled frame is never a stale one). Frames get increasing global numbers
``g`` and live at ``g % frame_capacity``; after ``W`` frames were written, exactly the frames
``g >= W - frame_capacity`` are intact. A frame is reused only if it is at most ``reuse_window``
frames older than the write cursor ``W0`` at the start of the add, so every frame of a
transition added then is ``>= floor = W0 - reuse_window``. ``floor`` never decreases from one
transition to the next, so the transitions whose frames are intact are a suffix of the FIFO:
after every add, the oldest transitions with ``floor < W - frame_capacity`` are evicted (as well
as those beyond ``capacity``). ``frame_capacity = capacity * (1 + frame_margin) + reuse_window``
keeps that eviction from ever firing while episodes are longer than ``1 / frame_margin`` steps;
with more resets than that the buffer simply holds fewer than ``capacity`` transitions.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence

import numpy as np
import torch

from sc2hrl.learning.replay import Batch, check_fits, mark_experts, storage_dtype

META_BYTES = 8 + 4 + 4 + 4 + 4 + 4 + 8  # action, reward, terminated, k, obs slot, next slot, floor


class FrameReplayBuffer:
    """Uniform replay of ``(s, a, R, s', terminated, k)`` with each frame stored once.

    Same interface as :class:`~sc2hrl.learning.replay.ReplayBuffer`; ``add`` and ``add_batch``
    take the env ``stream`` (``add_batch`` rows are streams ``0..n-1`` unless ``streams`` is
    given). See the module docstring for the sharing rule and the eviction invariant.

    Args:
        capacity: transitions kept at most.
        obs_shape, obs_dtype, device, seed: as for ``ReplayBuffer``.
        streams: env streams that interleave their transitions (``num_envs``).
        lookback: recent frames per stream a new observation is compared with (``n_step``).
        frame_margin: extra frames, as a fraction of ``capacity``, for episode starts.
        reuse_window: max age (in frames) of a reused frame; None sizes it from streams/lookback.
        keep_expert, expert_fraction: must be unset (``ReplayBuffer`` keeps demonstrations; the config
            keys are shared).
    """

    def __init__(self, capacity: int, obs_shape: Sequence[int], obs_dtype: str = "uint8",
                 device: str | torch.device = "cpu", seed: int = 0, streams: int = 1, lookback: int = 1,
                 frame_margin: float = 0.02, reuse_window: int | None = None, keep_expert: bool = False,
                 expert_fraction: float | None = None):
        if capacity <= 0:
            raise ValueError(f"replay.capacity must be > 0, got {capacity}")
        if keep_expert or expert_fraction is not None:  # its FIFO evicts by frame age: no slots can be set apart
            raise ValueError("replay.keep_expert and replay.expert_fraction need replay=uniform: replay=frames "
                             "cannot keep demonstrations apart")
        self.capacity = int(capacity)
        self.obs_shape = tuple(obs_shape)
        self.device = torch.device(device)
        self.lookback = max(1, int(lookback))
        self.reuse_window = self.default_window(streams, self.lookback) if reuse_window is None else int(reuse_window)
        self.frame_capacity = self.frames_for(self.capacity, frame_margin, self.reuse_window)
        dt = storage_dtype(obs_dtype)
        check_fits(self.capacity, self.obs_shape, obs_dtype, self.device,
                   need=self.footprint(self.capacity, self.obs_shape, obs_dtype, streams, self.lookback,
                                       frame_margin, self.reuse_window))
        self.frames = torch.zeros((self.frame_capacity, *self.obs_shape), dtype=dt, device=self.device)
        self.obs_slot = torch.zeros(self.capacity, dtype=torch.int32, device=self.device)
        self.next_slot = torch.zeros(self.capacity, dtype=torch.int32, device=self.device)
        self.action = torch.zeros(self.capacity, dtype=torch.int64, device=self.device)
        self.reward = torch.zeros(self.capacity, dtype=torch.float32, device=self.device)
        self.terminated = torch.zeros(self.capacity, dtype=torch.float32, device=self.device)
        self.k = torch.ones(self.capacity, dtype=torch.float32, device=self.device)
        self.expert: torch.Tensor | None = None  # bool marks, allocated by the first add_batch with some
        self.floor = np.zeros(self.capacity, dtype=np.int64)  # host side: only eviction reads it
        self.recent: dict[int, deque] = {}  # stream -> deque of (global frame number, host frame)
        self.written = 0  # frames written so far (global numbering)
        self.added = 0  # transitions added so far
        self.lo = 0  # global number of the oldest live transition
        self.generator = torch.Generator(device=self.device)
        self.generator.manual_seed(int(seed))

    # -- sizing ------------------------------------------------------------------------------
    @staticmethod
    def default_window(streams: int, lookback: int) -> int:
        """Frames written between a frame and its reuse: each of ``streams`` writes at most
        ``lookback + 1`` per step over ``lookback`` steps; doubled for slack."""
        return 2 * (lookback + 1) * lookback * max(1, int(streams)) + 64

    @staticmethod
    def frames_for(capacity: int, frame_margin: float, reuse_window: int) -> int:
        return int(capacity) + math.ceil(float(frame_margin) * int(capacity)) + int(reuse_window)

    @classmethod
    def footprint(cls, capacity: int, obs_shape: Sequence[int], obs_dtype: str, streams: int = 1,
                  lookback: int = 1, frame_margin: float = 0.02, reuse_window: int | None = None) -> int:
        """Bytes the buffer will hold, computed without allocating: about one frame per transition."""
        window = cls.default_window(streams, lookback) if reuse_window is None else int(reuse_window)
        frame = int(np.prod(obs_shape)) * torch.empty((), dtype=storage_dtype(obs_dtype)).element_size()
        recent = max(1, int(streams)) * 2 * max(1, int(lookback)) * frame
        return cls.frames_for(capacity, frame_margin, window) * frame + int(capacity) * META_BYTES + recent

    @property
    def size(self) -> int:
        return self.added - self.lo

    def __len__(self) -> int:
        return self.size

    def nbytes(self) -> int:
        """Bytes held by the preallocated storage (frames, per-transition fields, host copies)."""
        tensors = [self.frames, self.obs_slot, self.next_slot, self.action, self.reward, self.terminated, self.k]
        tensors += [] if self.expert is None else [self.expert]
        recent = sum(f.nbytes for q in self.recent.values() for _, f in q)
        return sum(t.element_size() * t.nelement() for t in tensors) + self.floor.nbytes + recent

    # -- writing -----------------------------------------------------------------------------
    def _host(self, x) -> np.ndarray:
        """``x`` cast to the storage dtype on the host, the way the plain buffer casts it."""
        return torch.as_tensor(np.asarray(x)).to(self.frames.dtype).numpy()

    def _find(self, stream: int, frame: np.ndarray, start: int) -> int | None:
        """Global number of a recent frame of ``stream`` equal to ``frame`` (young enough to reuse)."""
        for g, f in reversed(self.recent.get(stream, ())):
            if start - g <= self.reuse_window and np.array_equal(f, frame):
                return g
        return None

    def add(self, obs, action: int, reward: float, next_obs, terminated: bool, k: int = 1,
            stream: int = 0, expert: bool | None = None) -> None:
        """Store one transition of env ``stream``, evicting the oldest as needed (``expert`` as
        for :meth:`add_batch`)."""
        self.add_batch(np.asarray(obs)[None], [action], [reward], np.asarray(next_obs)[None], [terminated],
                       [k], streams=[stream], expert=None if expert is None else [bool(expert)])

    def add_batch(self, obs, action, reward, next_obs, terminated, k=None, streams=None, expert=None) -> None:
        """Store ``n`` transitions, row ``i`` from stream ``streams[i]`` (default ``i``); ``expert``
        as for ``ReplayBuffer.add_batch`` (whether a scripted expert chose the actions)."""
        obs, next_obs = self._host(obs), self._host(next_obs)
        n = obs.shape[0]
        if n > self.capacity or 2 * n > self.frame_capacity - self.reuse_window:
            raise ValueError(f"cannot add {n} transitions to a replay of capacity {self.capacity}")
        streams = range(n) if streams is None else [int(s) for s in streams]
        start = self.written
        new, o_idx, n_idx = [], np.empty(n, np.int64), np.empty(n, np.int64)
        for i, s in enumerate(streams):
            for frame, out in ((obs[i], o_idx), (next_obs[i], n_idx)):
                g = self._find(s, frame, start)
                if g is None:
                    g = start + len(new)
                    new.append(frame)
                    self.recent.setdefault(s, deque(maxlen=2 * self.lookback)).append((g, frame.copy()))
                out[i] = g
        if new:
            slots = torch.arange(start, start + len(new), device=self.device) % self.frame_capacity
            self.frames[slots] = torch.as_tensor(np.stack(new), device=self.device)
        self.written = start + len(new)
        idx = (np.arange(n) + self.added) % self.capacity
        t = torch.as_tensor(idx, device=self.device)
        self.obs_slot[t] = torch.as_tensor(o_idx % self.frame_capacity, dtype=torch.int32, device=self.device)
        self.next_slot[t] = torch.as_tensor(n_idx % self.frame_capacity, dtype=torch.int32, device=self.device)
        self.action[t] = torch.as_tensor(np.asarray(action), device=self.device).long()
        self.reward[t] = torch.as_tensor(np.asarray(reward, dtype=np.float32), device=self.device)
        self.terminated[t] = torch.as_tensor(np.asarray(terminated, dtype=np.float32), device=self.device)
        self.k[t] = 1.0 if k is None else torch.as_tensor(np.asarray(k, dtype=np.float32), device=self.device)
        self.expert = mark_experts(self.expert, self.capacity, t, n, expert, self.device)
        self.floor[idx] = start - self.reuse_window
        self.added += n
        self.lo = max(self.lo, self.added - self.capacity)
        oldest_intact = self.written - self.frame_capacity
        while self.floor[self.lo % self.capacity] < oldest_intact:  # stops at the new ones at the latest
            self.lo += 1

    # -- reading -----------------------------------------------------------------------------
    def gather(self, idx: torch.Tensor) -> Batch:
        """The transitions at positions ``idx`` (0 = the oldest live one), observations as float32."""
        t = (torch.as_tensor(idx, device=self.device) + self.lo) % self.capacity
        return Batch(self.frames[self.obs_slot[t].long()].float(), self.action[t], self.reward[t],
                     self.frames[self.next_slot[t].long()].float(), self.terminated[t], self.k[t],
                     expert=None if self.expert is None else self.expert[t])

    def sample(self, batch_size: int) -> Batch:
        """A uniform mini-batch (with replacement) of the live transitions."""
        if self.size == 0:
            raise RuntimeError("cannot sample from an empty replay buffer")
        return self.gather(torch.randint(0, self.size, (batch_size,), generator=self.generator, device=self.device))

    def sample_many(self, batch_size: int, n: int) -> Batch:
        """``n`` mini-batches stacked along dim 0: the same as ``n`` successive :meth:`sample` calls."""
        return self.sample(n * batch_size)

    # -- checkpoints -------------------------------------------------------------------------
    FIELDS = ("obs_slot", "next_slot", "action", "reward", "terminated", "k")

    def state_dict(self) -> dict:
        """Frames and per-transition fields written so far, cursors, stream memories, rng."""
        n, f = min(self.added, self.capacity), min(self.written, self.frame_capacity)
        state = {name: getattr(self, name)[:n].clone() for name in self.FIELDS}
        if self.expert is not None:
            state["expert"] = self.expert[:n].clone()
        recent = {s: (torch.tensor([g for g, _ in q]), torch.as_tensor(np.stack([f for _, f in q])))
                  for s, q in self.recent.items() if q}
        state.update(frames=self.frames[:f].clone(), floor=torch.from_numpy(self.floor[:n].copy()),
                     written=self.written, added=self.added, lo=self.lo, frame_capacity=self.frame_capacity,
                     recent=recent, generator=self.generator.get_state())
        return state

    def load_state_dict(self, state: dict) -> None:
        if int(state["frame_capacity"]) != self.frame_capacity:
            raise ValueError(f"checkpointed frame replay has {state['frame_capacity']} frames, "
                             f"this one {self.frame_capacity}: use the same capacity and env count")
        n, f = min(int(state["added"]), self.capacity), len(state["frames"])
        for name in self.FIELDS:
            getattr(self, name)[:n] = state[name].to(self.device)
        self.frames[:f] = state["frames"].to(self.device)
        self.expert = None
        if "expert" in state:
            self.expert = torch.zeros(self.capacity, dtype=torch.bool, device=self.device)
            self.expert[:n] = state["expert"].to(self.device)
        self.floor[:n] = state["floor"].numpy()
        self.written, self.added, self.lo = int(state["written"]), int(state["added"]), int(state["lo"])
        self.recent = {int(s): deque(zip(g.tolist(), f.numpy().copy()), maxlen=2 * self.lookback)
                       for s, (g, f) in state["recent"].items()}
        self.generator.set_state(state["generator"])
