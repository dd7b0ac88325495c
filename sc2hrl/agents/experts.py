"""Scripted experts for supervised episodes: ``expert(obs, info) -> action index``.

Each maps a continuous control law onto the env's normalised discrete actions
(``action_values``, e.g. ``[-1, 0, 1]``) by picking the nearest level.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


class _Expert:
    def __init__(self, action_values: Sequence[float] = (-1.0, 0.0, 1.0)):
        self.action_values = np.asarray(action_values, dtype=np.float64)

    def nearest(self, u: float) -> int:
        """Index of the action level nearest to the normalised command ``u``."""
        return int(np.argmin(np.abs(self.action_values - np.clip(u, -1.0, 1.0))))


class CartPoleExpert(_Expert):
    """PD control of pole angle and cart position: balances indefinitely from CartPole's starts."""

    def __call__(self, obs, info=None) -> int:
        x, x_dot, theta, theta_dot = np.asarray(obs, dtype=np.float64)
        u = 10.0 * theta + 2.0 * theta_dot + 0.1 * x + 0.3 * x_dot
        return self.nearest(u)


class AcrobotExpert(_Expert):
    """Energy pumping: torque in the direction of the second joint's velocity (~90 steps to the line)."""

    def __call__(self, obs, info=None) -> int:
        dtheta2 = float(np.asarray(obs)[5])
        return self.nearest(1.0 if dtheta2 >= 0 else -1.0)


class PendulumExpert(_Expert):
    """Energy control for the swing-up, PD control near the top (gymnasium's g=10, l=1, m=1).

    With theta = 0 upright, ``E = thdot**2 / 2 - 15 (1 - cos theta)`` is 0 at rest on top and
    ``dE/dt = 3 u thdot``: pump (u along thdot) while E < 0, brake while E > 0.
    """

    def __call__(self, obs, info=None) -> int:
        cos, sin, thdot = np.asarray(obs, dtype=np.float64)
        theta = np.arctan2(sin, cos)
        if cos > 0.9:
            return self.nearest(-(5.0 * theta + 1.0 * thdot))
        energy = 0.5 * thdot**2 - 15.0 * (1.0 - cos)
        direction = 1.0 if thdot >= 0 else -1.0
        return self.nearest(direction if energy < 0 else -direction)
