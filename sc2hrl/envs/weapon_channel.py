"""``action_space.weapon_channel=true``: when the own weapons are ready, as one more observation channel.

A squad that stutter-steps (fires, steps back while its weapons cool down, fires again) outranges
roaches at equal speed: the scripted ``kite`` rule scores 77.8 on DefeatRoaches at step_mul 2 against
39 for the best rule that only chooses targets (``benchmarks/results/dr_targeting.md``). The feature
screen does not show a weapon's cooldown; pysc2's ``feature_units`` does (``weapon_cooldown``, game
loops, for the own units). This wrapper appends one channel, constant over the screen, of the share of
the own units whose weapon is ready, ``floor(LEVELS * share)`` in ``0..LEVELS`` (0 without own units):
constant, so a FullyConv reads it at every cell and in its pooled features (the grid's retreat and no-op
Q values). The floor keeps a threshold at a multiple of ``1 / LEVELS`` readable: KiteExpert steps back
below half, level < 2. (Rounding put 4 of 9 ready marines and 5 of 9 on the same level 2, one side of
the expert's threshold each; the first kiting run, rounded, imitated the retreat where the expert fired.)

Every step's info also carries ``info["units"]``: the living units as pysc2's ``feature_units`` lists
them, the columns :data:`COLUMNS` only (alliance, pixel x and y, health, weapon cooldown), what
:class:`~sc2hrl.agents.minigame_experts.KiteExpert` reads. One MinigameEnv reads ``feature_units``
(``env.use_feature_units=true``, on the embedded engine and on the real game alike); the batched core
builds the same rows from its own unit arrays (``sc2hrl.engine.observation.feature_units``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from sc2hrl.envs.order_channel import StackedChannels, VectorStackedChannels, with_channels

LEVELS = 4
ALLIANCE, X, Y, HEALTH, COOLDOWN = range(5)  # the columns of info["units"]
SELF, ENEMY = 1, 4  # pysc2's alliances of the own units and of the enemies


def columns():
    """pysc2 ``FeatureUnit`` indices of the columns of ``info["units"]``."""
    from pysc2.lib.features import FeatureUnit as FU

    return [FU.alliance, FU.x, FU.y, FU.health, FU.weapon_cooldown]


def ready_level(units: np.ndarray) -> int:
    """``floor(LEVELS * share of the own units with weapon_cooldown 0)``; 0 without own units."""
    own = units[units[:, ALLIANCE] == SELF]
    return 0 if not len(own) else int(LEVELS * int((own[:, COOLDOWN] <= 0).sum()) // len(own))


class WeaponChannel(StackedChannels):
    """One MinigameEnv whose observations end with the weapon-ready channel (needs
    ``env.use_feature_units=true``: the cooldowns come from pysc2's ``feature_units``)."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        if not hasattr(env.unwrapped, "feature_units"):
            raise ValueError(f"action_space.weapon_channel=true needs a minigame env, not {type(env.unwrapped).__name__}")
        self.observation_space = with_channels(env.observation_space, 1, LEVELS)
        self._columns = columns()

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        units = np.asarray(self.env.unwrapped.feature_units(), np.float64)
        units = units[:, self._columns] if len(units) else np.zeros((0, len(self._columns)))
        info["units"] = units
        return np.concatenate([obs, np.full((1, *obs.shape[1:]), ready_level(units), obs.dtype)], axis=0)


class VectorWeaponChannel(VectorStackedChannels):
    """The same for the batched engine core: every world's channel, and ``info["units"]`` per world."""

    def __init__(self, envs: gym.vector.VectorEnv):
        super().__init__(envs)
        if not hasattr(envs.unwrapped, "feature_units"):
            raise ValueError(f"action_space.weapon_channel=true needs minigame envs (env.batched=true or one env), "
                             f"not {type(envs.unwrapped).__name__}")
        self.single_observation_space = with_channels(envs.single_observation_space, 1, LEVELS)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self._columns = columns()

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        base = self.env.unwrapped
        units = [np.asarray(base.feature_units(w), np.float64)[:, self._columns] for w in range(self.num_envs)]
        info["units"] = units
        levels = np.array([ready_level(u) for u in units], obs.dtype)
        plane = np.broadcast_to(levels[:, None, None, None], (obs.shape[0], 1, *obs.shape[2:]))
        return np.concatenate([obs, plane], axis=1)


def add_weapon_channel(env):
    """Wrap ``env`` (one env or a vector env) with its weapon-ready channel."""
    return VectorWeaponChannel(env) if isinstance(env, gym.vector.VectorEnv) else WeaponChannel(env)
