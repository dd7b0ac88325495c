"""``target``: the enemy the last Attack_screen click landed on, where it is now.

A squad that stutter-steps on DefeatRoaches replaces its attack order with a move at every step back,
and must click its target again when it fires again. Which roach it clicks decides the fight: the
scripted ``KiteExpert`` firing at the weakest roach scores 61.06 on 100 batched test worlds when it
sees the hit points in the 4 levels of the observation's HP channel and breaks the ties by unit slot,
59.51 when it breaks them towards the roach it clicked last, and 38.67 when it breaks them at random
every step (``benchmarks/dr_memory.py``, ``benchmarks/results/defeat_roaches/dr_memory.md``): what a focus-firing squad
needs is a choice that stays put, which a network that sees no unit slots gets from a memory of its
target. The feature screen holds none, and the order channel (the cell of the last click) loses it as
the roach walks off that cell. This channel marks, at every step, the cell where the unit the last
Attack_screen click landed on stands now: the enemy nearest to the click's pixel within its radius
plus one pixel (the engine's "unit under the cursor" lookup, up to the pixels' rounding), followed by
its tag in pysc2's ``feature_units``. A click on empty ground (an attack-move) clears it, and so do
the unit's death and a reset; a no-op or a Move (the grid's retreat) keeps it. It is the agent's own
previous action and the feature units, so it means the same on the embedded engine and on the real
game (one env needs ``env.use_feature_units=true``).
"""

from __future__ import annotations

import numpy as np
from pysc2.lib.features import FeatureUnit as FU

from sc2hrl.engine.functions import ATTACK_SCREEN
from sc2hrl.engine.units import ENEMY
from sc2hrl.envs.channels.base import Channel, draw_pixel

NONE = -1  # no tracked unit


class Enemies:
    """The enemies of one observation: their tags (int64: the real game's are 64-bit) and their
    pixel ``(x, y)`` and radius rows, from pysc2 ``feature_units``."""

    def __init__(self, feature_units=None):
        units = np.zeros((0, len(FU)), np.int64) if feature_units is None else np.asarray(feature_units)
        units = units[units[:, FU.alliance] == ENEMY] if len(units) else units[:0]
        self.tags = units[:, FU.tag].astype(np.int64)
        self.xyr = units[:, [FU.x, FU.y, FU.radius]].astype(np.float64)

    def __len__(self) -> int:
        return len(self.tags)


class TargetChannel(Channel):
    """One 0/1 plane: the cell of the enemy the last Attack_screen click landed on (per world: its tag)."""

    def __init__(self, base, num_worlds: int):
        super().__init__(base, num_worlds)
        actions = base.actions
        if not hasattr(base, "feature_units"):
            raise ValueError(f"env.channels: target needs a minigame env, not {type(base).__name__}")
        attacks = any(actions.function_of(i) == ATTACK_SCREEN for i in range(actions.n))
        if not attacks or getattr(actions, "needs_army", True):
            raise ValueError("env.channels: target needs a grid space whose clicks are Attack_screen "
                             f"(action_space.function=Attack_screen), not {type(actions).__name__} "
                             f"with {getattr(actions, 'function_id', '?')}")
        if actions.per_unit:
            raise ValueError("env.channels: target tracks the squad's target; with action_space.per_unit=true "
                             "each unit has its own: not supported")
        self._none = np.zeros(self.shape, np.uint8)  # the mark without a target, shared (never written)
        self.tags = np.full(self.num_worlds, NONE, np.int64)
        self.enemies = [Enemies()] * self.num_worlds

    def clicked(self, index: int, tag: int, enemies: Enemies, screen=None) -> int:
        """The tracked tag after action ``index`` in a state with ``enemies`` (and feature ``screen``, which
        a snapping grid reads): the enemy under an Attack_screen click (NONE when it lands on none);
        ``tag`` unchanged by any other action."""
        actions = self.base.actions
        pixel = actions.target(int(index), None, None, screen)
        if pixel is None or actions.function_of(int(index)) != ATTACK_SCREEN:
            return tag
        if not len(enemies):
            return NONE
        d = np.hypot(enemies.xyr[:, 0] - pixel[0], enemies.xyr[:, 1] - pixel[1])
        k = int(np.argmin(d))
        return int(enemies.tags[k]) if d[k] <= enemies.xyr[k, 2] + 1.0 else NONE

    def mark(self, tag: int, enemies: Enemies) -> tuple[int, np.ndarray]:
        """(the tag, NONE once that unit is gone; the 0/1 mark of its cell, zeros without one)."""
        if tag != NONE:
            rows = np.flatnonzero(enemies.tags == tag)
            if len(rows):
                x, y = enemies.xyr[rows[0], :2]
                return tag, draw_pixel(self.base.observation, (x, y))
        return NONE, self._none

    def reset(self, w):
        self.tags[w] = NONE

    def before_step(self, w, action):
        screen = self.base.screen(w) if self.base.actions.needs_screen else None
        self.tags[w] = self.clicked(action, int(self.tags[w]), self.enemies[w], screen)

    def draw(self, w, info):
        self.enemies[w] = Enemies(self.base.feature_units(w))
        self.tags[w], mark = self.mark(int(self.tags[w]), self.enemies[w])
        return mark[None]
