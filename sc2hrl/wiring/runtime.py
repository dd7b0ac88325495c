"""Process-wide settings of a run: torch threads, the C allocator, the engine's game loop and the global seeds."""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import random
import sys

import numpy as np
import torch
from threadpoolctl import threadpool_limits

from sc2hrl.engine import mechanics

# glibc mallopt parameters (malloc.h)
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3
KEEP_BELOW = 64 << 20  # blocks up to 64 MiB come from (and return to) the heap; larger ones are mmap'ed


def set_threads(num_threads: int) -> None:
    """``torch.set_num_threads`` and the same limit on numpy's BLAS (0 keeps both defaults), and
    :func:`keep_freed_memory`.

    numpy's wheels bring their own OpenBLAS, which runs a product on every core from a modest size
    on (a 256 x 256 matrix-vector product already): acting through ``MLP.numpy_q`` then wakes a
    second thread for ~10 us of arithmetic, and where the other core is busy (a second run, the
    env) a 64 x 256 x 256 product took 4-16 ms instead of 0.15 (measured here beside a training
    job). threadpoolctl sets OpenBLAS's (or any BLAS's) thread count in process, after numpy is
    imported, where the ``OPENBLAS_NUM_THREADS`` variable would be read too late."""
    if num_threads < 0:
        raise ValueError(f"num_threads must be >= 0, got {num_threads}")
    if num_threads > 0:
        torch.set_num_threads(num_threads)
        threadpool_limits(limits=num_threads, user_api="blas")
    keep_freed_memory()


@functools.cache
def keep_freed_memory() -> bool:
    """Let glibc keep freed blocks of up to 64 MiB for reuse instead of unmapping them.

    A gradient step allocates and frees the same activation tensors over and over. glibc serves
    blocks above its (adaptive) mmap threshold with fresh mappings, and every first touch of a
    fresh page is a page fault: in the chunked target forward of a CartPole DQN burst (1024 rows x
    256 floats) a ReLU and a bias copy took ~0.7 ms each instead of ~0.05 ms, ~14% of the step
    (torch.profiler over ``optimise_many`` bursts; the setting is process-wide, so
    ``benchmarks/update_step.py`` cannot show it side by side, ``benchmarks/dqn_speed.py`` runs with it). PyTorch's CPU tuning guide recommends another allocator
    (jemalloc, tcmalloc) for the same reason; raising glibc's thresholds does it in process. Only
    on glibc (Linux); elsewhere, or if the call fails, nothing changes. Returns whether it applied.
    """
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, KEEP_BELOW)) and bool(mallopt(M_TRIM_THRESHOLD, 2 * KEEP_BELOW))


def set_engine_kernel(name: str = "auto") -> str:
    """``engine_kernel=``: the embedded engine's game loop for this process (``auto``: numba where it is
    installed; ``numba``; ``numpy``). The two leave the same state bit for bit
    (``tests/engine/test_kernel.py``), so a run's results do not depend on it, only its speed."""
    return mechanics.set_kernel(name)


def seed_everything(seed: int) -> None:
    """Seed python's, numpy's and torch's global generators."""
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)
