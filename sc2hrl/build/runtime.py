"""Process-wide settings of a run: torch threads and the global seeds."""

from __future__ import annotations

import random

import numpy as np
import torch


def set_threads(num_threads: int) -> None:
    """``torch.set_num_threads`` (0 keeps torch's default)."""
    if num_threads < 0:
        raise ValueError(f"num_threads must be >= 0, got {num_threads}")
    if num_threads > 0:
        torch.set_num_threads(num_threads)


def seed_everything(seed: int) -> None:
    """Seed python's, numpy's and torch's global generators."""
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)
