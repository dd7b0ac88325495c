"""Exploration schedules."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ExponentialEpsilon:
    """The report's decay: ``eps = end + (start - end) * exp(-n / decay)``, n = total steps taken."""

    start: float = 0.95
    end: float = 0.01
    decay: float = 40000.0

    def __post_init__(self):
        if not 0.0 <= self.end <= self.start <= 1.0:
            raise ValueError(f"epsilon needs 0 <= eps_end <= eps_start <= 1, got start={self.start} end={self.end}")
        if self.decay <= 0:
            raise ValueError(f"eps_decay must be > 0, got {self.decay}")

    def __call__(self, step: int) -> float:
        return self.end + (self.start - self.end) * math.exp(-step / self.decay)


@dataclass(frozen=True)
class LinearEpsilon:
    """Linear decay from ``start`` to ``end`` over ``decay`` steps, then constant (SB3's and
    CleanRL's schedule: their ``exploration_fraction * total_timesteps`` is ``decay`` here)."""

    start: float = 1.0
    end: float = 0.05
    decay: float = 10000.0

    def __post_init__(self):
        ExponentialEpsilon(self.start, self.end, self.decay)  # same checks

    def __call__(self, step: int) -> float:
        return self.end + (self.start - self.end) * max(0.0, 1.0 - step / self.decay)


SCHEDULES = {"exponential": ExponentialEpsilon, "linear": LinearEpsilon}
