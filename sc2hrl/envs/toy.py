"""Toy problems with the 2019 report's normalised 3-action space and 1500-step limit.

Every toy env has a ``Discrete(n)`` action space whose index ``i`` means the normalised
action ``action_values[i]`` in ``[-1, 1]`` (``[-1, 0, +1]`` for three actions), scaled to
the problem's physical force or torque:

* ``sc2hrl/ToyCartPole-v0``: push left / no push / push right with ``force_mag * a``
  (gymnasium's CartPole physics, which has no no-op); reward +1 per step; terminates when
  the pole passes 12 degrees or the cart leaves +-2.4.
* ``sc2hrl/ToyAcrobot-v0``: torque -1 / 0 / +1 on the joint (gymnasium's Acrobot, already
  normalised); reward -1 per step, 0 on the terminal step (end effector above the line).
* ``sc2hrl/ToyPendulum-v0``: torque clockwise / none / counter-clockwise with
  ``max_torque * a``; reward +1 per step while upright (``|theta| < upright_angle``), else 0.
  ``sc2hrl/ToyPendulum5-v0`` offers five torque levels ``[-1, -0.5, 0, 0.5, 1]``, the
  report's own suggestion against its zero-reward outliers.
  ``reset(options={"start": "down"})`` starts straight down at rest (the hard case).

All are truncated at 1500 steps by gymnasium's ``TimeLimit`` (registered ``max_episode_steps``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.envs.classic_control.acrobot import AcrobotEnv
from gymnasium.envs.classic_control.cartpole import CartPoleEnv
from gymnasium.envs.classic_control.pendulum import PendulumEnv, angle_normalize

MAX_EPISODE_STEPS = 1500
THREE_ACTIONS = (-1.0, 0.0, 1.0)
FIVE_ACTIONS = (-1.0, -0.5, 0.0, 0.5, 1.0)


class ToyCartPole(CartPoleEnv):
    """CartPole with actions push-left / no-op / push-right and +1 reward per step."""

    action_values = THREE_ACTIONS

    def __init__(self, render_mode: str | None = None):
        super().__init__(render_mode=render_mode)
        self.action_space = spaces.Discrete(len(self.action_values))

    def step(self, action):
        assert self.action_space.contains(action), f"{action!r} invalid"
        assert self.state is not None, "Call reset before using step method."
        x, x_dot, theta, theta_dot = self.state
        force = self.force_mag * self.action_values[int(action)]
        costheta, sintheta = np.cos(theta), np.sin(theta)
        temp = (force + self.polemass_length * theta_dot**2 * sintheta) / self.total_mass
        thetaacc = (self.gravity * sintheta - costheta * temp) / (
            self.length * (4.0 / 3.0 - self.masspole * costheta**2 / self.total_mass)
        )
        xacc = temp - self.polemass_length * thetaacc * costheta / self.total_mass
        x, x_dot = x + self.tau * x_dot, x_dot + self.tau * xacc
        theta, theta_dot = theta + self.tau * theta_dot, theta_dot + self.tau * thetaacc
        self.state = np.array((x, x_dot, theta, theta_dot), dtype=np.float64)
        terminated = bool(
            abs(x) > self.x_threshold or abs(theta) > self.theta_threshold_radians
        )
        if self.render_mode == "human":
            self.render()
        return np.array(self.state, dtype=np.float32), 1.0, terminated, False, {}


class ToyAcrobot(AcrobotEnv):
    """gymnasium's Acrobot: torque -1/0/+1 already; -1 per step, 0 on the terminal step."""

    action_values = THREE_ACTIONS


class ToyPendulum(PendulumEnv):
    """Pendulum with discrete normalised torques and +1 reward per upright step."""

    action_values = THREE_ACTIONS

    def __init__(self, render_mode: str | None = None, g: float = 10.0, upright_angle: float = 0.3):
        super().__init__(render_mode=render_mode, g=g)
        if not 0 < upright_angle < np.pi:
            raise ValueError(f"upright_angle must be in (0, pi), got {upright_angle}")
        self.upright_angle = float(upright_angle)
        self.action_space = spaces.Discrete(len(self.action_values))

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        options = dict(options or {})
        start = options.pop("start", "random")
        if start not in ("random", "down"):
            raise ValueError(f"start must be 'random' or 'down', got {start!r}")
        obs, info = super().reset(seed=seed, options=options or None)
        if start == "down":
            self.state = np.array([np.pi, 0.0])
            obs = self._get_obs()
        return obs, info

    def step(self, action):
        assert self.action_space.contains(action), f"{action!r} invalid"
        torque = np.array([self.max_torque * self.action_values[int(action)]], dtype=np.float32)
        obs, _, terminated, truncated, info = super().step(torque)
        upright = abs(angle_normalize(self.state[0])) < self.upright_angle
        return obs, float(upright), terminated, truncated, info


class ToyPendulum5(ToyPendulum):
    """ToyPendulum with five torque levels [-1, -0.5, 0, 0.5, 1]."""

    action_values = FIVE_ACTIONS


TOY_IDS = {
    "sc2hrl/ToyCartPole-v0": ToyCartPole,
    "sc2hrl/ToyAcrobot-v0": ToyAcrobot,
    "sc2hrl/ToyPendulum-v0": ToyPendulum,
    "sc2hrl/ToyPendulum5-v0": ToyPendulum5,
}


def register_toys() -> None:
    """Register the toy problems' gymnasium ids with the 1500-step limit (idempotent)."""
    for env_id, cls in TOY_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=f"{cls.__module__}:{cls.__name__}",
                         max_episode_steps=MAX_EPISODE_STEPS)
