"""Unit game data for the embedded minigames (StarCraft II API values at Normal game speed).

Every number comes from SC2 game data (the project's calibration notes, FACTS section 2), never from fitting
scores. Speeds and cooldowns are converted to game loops: 16 loops per game second, so a speed of
2.25/s is 0.140625 world units per loop. (Liquipedia's Faster-speed values, 3.15/s and 0.61 s, are
the same data multiplied by 1.4; mixing them with 16 loops/s would make units 1.4x too fast.)

Units are stored as small integer *kinds* (an index into the tables below); ``GAME_TYPE`` maps a
kind to the SC2 unit type id that the observations carry.
"""

from __future__ import annotations

import dataclasses

import numpy as np

LOOPS_PER_SECOND = 16

SELF, ALLY, NEUTRAL, ENEMY = 1, 2, 3, 4  # pysc2 PlayerRelative values
OWNER = {SELF: 1, NEUTRAL: 16, ENEMY: 2}  # SC2 player id (16 = neutral)

# Order kinds of a unit's queue (BatchedWorld.okind; slot 0 is the current order)
IDLE, MOVE, ATTACK_MOVE, ATTACK_UNIT, PATROL, HOLD = 0, 1, 2, 3, 4, 5


@dataclasses.dataclass(frozen=True)
class UnitData:
    """Static data of one unit type.

    Attributes:
      name: SC2 unit name.
      type_id: SC2 unit type id (``feature_screen.unit_type`` value).
      hp: maximum hit points.
      armor: armour subtracted from each incoming hit.
      damage: damage per hit (0 = cannot attack).
      range: weapon range, measured edge to edge as in SC2.
      cooldown_s: weapon cooldown in game seconds (Normal speed).
      speed: movement speed in world units per game second (Normal speed).
      radius: unit radius in world units.
      collides: whether the unit takes part in separation (ground units do; the beacon and the
        mineral shards do not).
      food: supply used (``player.food_used``).
    """

    name: str
    type_id: int
    hp: float
    armor: float
    damage: float
    range: float
    cooldown_s: float
    speed: float
    radius: float
    collides: bool
    food: int = 0


MARINE, ROACH, BEACON, SHARD = 0, 1, 2, 3

# Beacon and shard radii are not weapon data: the beacon is drawn with the radius of its scoring
# region (1.25, MoveToBeacon script); a NaturalMinerals shard with 0.5 (its footprint), and a
# marine picks it up when the two discs touch (centre distance <= 0.375 + 0.5).
UNITS: tuple[UnitData, ...] = (
    UnitData("Marine", 48, 45.0, 0.0, 6.0, 5.0, 0.8608, 2.25, 0.375, True, 1),
    UnitData("Roach", 110, 145.0, 1.0, 16.0, 4.0, 2.0, 2.25, 0.5, True, 2),
    UnitData("Beacon_Terran", 317, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.25, False),
    UnitData("NaturalMinerals", 1680, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, False),
)

# Target acquisition: an idle (or attack-moving, holding, patrolling) unit acquires the nearest
# enemy within weapon range + this margin (edge to edge). SC2 scans a little beyond weapon range
# before it starts to chase; the margin is an engine assumption, documented in docs/engine.md.
SCAN_MARGIN = 1.0
# An attacked unit's idle allies within this distance of it join the fight (SC2's "help" alert).
ALERT_RADIUS = 6.0
# A chased auto-target is dropped beyond scan range + this leash.
LEASH = 4.0

# Vectorised tables, indexed by kind.
GAME_TYPE = np.array([u.type_id for u in UNITS], dtype=np.int32)
HP_MAX = np.array([u.hp for u in UNITS])
ARMOR = np.array([u.armor for u in UNITS])
DAMAGE = np.array([u.damage for u in UNITS])
RANGE = np.array([u.range for u in UNITS])
COOLDOWN = np.array([u.cooldown_s * LOOPS_PER_SECOND for u in UNITS])
SPEED = np.array([u.speed / LOOPS_PER_SECOND for u in UNITS])
RADIUS = np.array([u.radius for u in UNITS])
COLLIDES = np.array([u.collides for u in UNITS])
CAN_ATTACK = DAMAGE > 0
COMBATANT = HP_MAX > 0  # units that can be attacked
FOOD = np.array([u.food for u in UNITS], dtype=np.int32)
KIND_OF_TYPE = {u.type_id: k for k, u in enumerate(UNITS)}


def hit_damage(attacker_kind, target_kind):
    """Damage of one hit after armour (SC2's minimum of 0.5 per hit)."""
    return np.maximum(DAMAGE[attacker_kind] - ARMOR[target_kind], 0.5)
