"""``weapon``: when the own weapons are ready, as one plane.

A squad that stutter-steps (fires, steps back while its weapons cool down, fires again) outranges
roaches at equal speed: the scripted ``kite`` rule scores 77.8 on DefeatRoaches at step_mul 2 against
39 for the best rule that only chooses targets (``benchmarks/results/defeat_roaches/dr_targeting.md``). The feature
screen does not show a weapon's cooldown; pysc2's ``feature_units`` does (``weapon_cooldown``, game
loops, for the own units). This channel is one plane, constant over the screen, of the share of the
own units whose weapon is ready, ``floor(LEVELS * share)`` in ``0..LEVELS`` (0 without own units):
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

import numpy as np
from pysc2.lib.features import FeatureUnit as FU

from sc2hrl.engine.units import SELF
from sc2hrl.envs.channels.base import Channel

LEVELS = 4
ALLIANCE, X, Y, HEALTH, COOLDOWN = range(5)  # the columns of info["units"]
COLUMNS = [FU.alliance, FU.x, FU.y, FU.health, FU.weapon_cooldown]  # their pysc2 FeatureUnit indices


def ready_level(units: np.ndarray) -> int:
    """``floor(LEVELS * share of the own units with weapon_cooldown 0)``; 0 without own units."""
    own = units[units[:, ALLIANCE] == SELF]
    return 0 if not len(own) else int(LEVELS * int((own[:, COOLDOWN] <= 0).sum()) // len(own))


def unit_rows(feature_units) -> np.ndarray:
    """float64 (n, 5): the :data:`COLUMNS` of pysc2 ``feature_units`` rows."""
    units = np.asarray(feature_units, np.float64)
    return units[:, COLUMNS] if len(units) else np.zeros((0, len(COLUMNS)))


class WeaponChannel(Channel):
    """One plane, the weapon-ready level; ``info["units"]`` (needs ``env.use_feature_units=true`` on a
    façade: the cooldowns come from pysc2's ``feature_units``)."""

    high = LEVELS

    def __init__(self, base, num_worlds: int):
        super().__init__(base, num_worlds)
        if not hasattr(base, "feature_units"):
            raise ValueError(f"env.channels: weapon needs a minigame env, not {type(base).__name__}")

    def draw(self, w, info):
        units = unit_rows(self.base.feature_units(w))
        info["units"] = units
        return np.full((1, *self.shape), ready_level(units), np.uint8)
