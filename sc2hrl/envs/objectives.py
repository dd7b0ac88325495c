"""The minigames' objectives as seen on the feature screen: beacon, mineral shards, enemies.

A skill of the hierarchical agent pursues one objective. This module says, from the raw
``(27, S, S)`` feature screen alone (so the same code reads the embedded engine and the real
game):

- whether the objective is still on screen (:func:`present`: a skill's termination test),
- where to go for it (:func:`goal`: the scripted skills' target),
- and it gives :class:`ObjectiveChannels`, an observation that shows the army and one
  objective only. A skill trained on MoveToBeacon with ``objective: beacon`` then sees exactly
  the same kind of input on the complex domain, where shards and roaches are also on screen;
  and :class:`ObjectiveMap`, the army and every objective in a channel of its own (a controller
  choosing between the skills must tell the beacon from the shards, which ``player_relative``
  shows alike as "neutral").

Unit types are SC2's ids (FACTS section 2): Beacon_Terran 317, the shards' NaturalMinerals 1680.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import units
from sc2hrl.envs import observations as ob

BEACON_TYPE, SHARD_TYPE = (int(units.GAME_TYPE[k]) for k in (units.BEACON, units.SHARD))
OBJECTIVES = ("beacon", "shards", "enemies")


def mask(screen: np.ndarray, objective: str) -> np.ndarray:
    """Boolean (..., S, S) mask of the objective's pixels in (..., 27, S, S) feature screens."""
    if objective == "beacon":
        return screen[..., ob.UNIT_TYPE, :, :] == BEACON_TYPE
    if objective == "shards":
        return screen[..., ob.UNIT_TYPE, :, :] == SHARD_TYPE
    if objective == "enemies":
        return screen[..., ob.PLAYER_RELATIVE, :, :] == ob.ENEMY
    raise ValueError(f"unknown objective {objective!r}, choose one of {list(OBJECTIVES)}")


def check(objective: str) -> str:
    """``objective`` itself, or a one-line error naming the valid ones."""
    objective = str(getattr(objective, "value", objective))
    if objective not in OBJECTIVES:
        raise ValueError(f"unknown objective {objective!r}, choose one of {list(OBJECTIVES)}")
    return objective


def present(screen: np.ndarray, objective: str) -> bool:
    """True while any pixel of the objective is on screen."""
    return bool(mask(screen, objective).any())


def goal(screen: np.ndarray, objective: str, army_xy) -> tuple[float, float] | None:
    """Where a scripted skill goes: the beacon's centre, the shard nearest to the army, the
    weakest enemy (nearest among equals); None when the objective is not on screen."""
    m = mask(screen, objective)
    if not m.any():
        return None
    if objective == "beacon":
        return tuple(ob._centroid(m))
    if objective == "enemies":
        hp = screen[ob.HP]
        m = m & (hp == hp[m].min())
    return tuple(ob._nearest_blob(m, army_xy))


class ObjectiveChannels(ob.Observation):
    """Two channels: the own units and one objective's units (0/1), optionally a third with
    the objective's HP ratio quantised to ``0..hp_levels`` (useful against roaches), and one more
    with every cell's closeness to the army's centre (``army_reach``).

    Every skill observation has the same shape whatever its objective, so the skills of a DSN
    array share one input format and a distilled student can share one trunk across them.

    ``army_reach`` (cells, 0: no such channel): ``clip(army_reach - d, 0, army_reach)``, ``d`` each
    cell's distance (in observation cells) to the centroid of the cells the own units occupy (all
    zeros without own units). A grid agent commands the whole army, and NearestShardExpert sends
    it to the shard nearest to its centre; FullyConv's convolutions see 7 x 7 cells around each Q
    value ([5, 3] kernels), so on a 20 x 20 grid "nearest to the army" is out of their sight
    unless an input channel carries it, as the per-unit agent's ``turn_channels=distance`` does for
    the marine in turn. A function of the screen alone, so a skill computes it in any env.
    """

    own_channel = 0
    objective_channel = 1

    def __init__(self, objective: str = "beacon", height: int = 20, width: int = 20, hp_levels: int = 0,
                 army_reach: int = 0):
        super().__init__(height, width)
        self.objective = check(objective)
        if hp_levels < 0:
            raise ValueError(f"observation.hp_levels must be >= 0, got {hp_levels}")
        if not 0 <= army_reach <= 255:
            raise ValueError(f"observation.army_reach must be in [0, 255] cells (uint8; 0: no channel), "
                             f"got {army_reach}")
        self.hp_levels, self.army_reach = int(hp_levels), int(army_reach)
        self.channels = 2 + (1 if self.hp_levels else 0) + (1 if self.army_reach else 0)
        rows, cols = np.indices((self.height, self.width))
        self._rows, self._cols = rows.astype(np.float32), cols.astype(np.float32)

    @property
    def high(self) -> int:
        return max(1, self.hp_levels, self.army_reach)

    def layers(self, screen):
        own = screen[..., ob.PLAYER_RELATIVE, :, :] == ob.SELF
        target = mask(screen, self.objective)
        out = [own, target]
        if self.hp_levels:
            hp = np.rint(np.clip(screen[..., ob.HP_RATIO, :, :], 0, 255) * self.hp_levels / 255.0)
            out.append(np.where(target, hp, 0))
        return np.stack(out, axis=-3).astype(np.uint8)

    def closeness(self, own: np.ndarray) -> np.ndarray:
        """(..., H, W) uint8: each cell's closeness to the centroid of the nonzero cells of ``own``
        (..., H, W), the own-unit channel at observation size; zeros where ``own`` is empty."""
        weight = (own > 0).astype(np.float32)
        count = weight.sum(axis=(-2, -1), keepdims=True)
        safe = np.maximum(count, 1.0)
        r0 = (weight * self._rows).sum(axis=(-2, -1), keepdims=True) / safe
        c0 = (weight * self._cols).sum(axis=(-2, -1), keepdims=True) / safe
        d = np.hypot(self._rows - r0, self._cols - c0)
        field = np.clip(np.rint(self.army_reach - d), 0, self.army_reach)
        return np.where(count > 0, field, 0).astype(np.uint8)

    def resized(self, out: np.ndarray) -> np.ndarray:
        if not self.army_reach:  # the closeness is measured in observation cells: after the resize
            return out
        return np.concatenate([out, self.closeness(out[..., 0, :, :])[..., None, :, :]], axis=-3)


class ObjectiveMap(ob.Observation):
    """The own units, then one 0/1 channel per objective of ``objectives`` (in that order), then
    optionally the HP ratio of every unit quantised to ``0..hp_levels``.

    For the complex domain's controller: ``player_relative`` (and :class:`~sc2hrl.envs.
    observations.UnitChannels`) shows the beacon and the mineral shards alike as "neutral", so
    from it a controller cannot tell which skill's objective is on screen; here each has its own
    channel, read exactly as the skills' termination test reads it (:func:`mask`).
    """

    own_channel = 0

    def __init__(self, objectives=OBJECTIVES, height: int = 32, width: int = 32, hp_levels: int = 0):
        super().__init__(height, width)
        self.objectives = tuple(check(o) for o in objectives)
        if not self.objectives:
            raise ValueError(f"observation.objectives: name at least one of {list(OBJECTIVES)}")
        if len(set(self.objectives)) != len(self.objectives):
            raise ValueError(f"observation.objectives names one twice: {list(self.objectives)}")
        if hp_levels < 0:
            raise ValueError(f"observation.hp_levels must be >= 0, got {hp_levels}")
        self.hp_levels = int(hp_levels)
        self.channels = 1 + len(self.objectives) + (1 if self.hp_levels else 0)

    @property
    def high(self) -> int:
        return max(1, self.hp_levels)

    def layers(self, screen):
        out = [screen[..., ob.PLAYER_RELATIVE, :, :] == ob.SELF, *(mask(screen, o) for o in self.objectives)]
        if self.hp_levels:
            out.append(np.rint(np.clip(screen[..., ob.HP_RATIO, :, :], 0, 255) * self.hp_levels / 255.0))
        return np.stack(out, axis=-3).astype(np.uint8)
