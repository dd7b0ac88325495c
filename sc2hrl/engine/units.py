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

# Order kinds of a unit's queue (BatchedWorld.okind; slot 0 is the current order). GATHER, RETURN and
# BUILD are the workers' (sc2hrl.engine.economy moves them; the combat and movement loop leaves them alone).
IDLE, MOVE, ATTACK_MOVE, ATTACK_UNIT, PATROL, HOLD, GATHER, RETURN, BUILD = 0, 1, 2, 3, 4, 5, 6, 7, 8


@dataclasses.dataclass(frozen=True)
class UnitData:
    """Static data of one unit type.

    Attributes:
      name: SC2 unit name.
      type_id: SC2 unit type id (``feature_screen.unit_type`` value).
      hp: maximum hit points (0: not attackable: the beacon, shards, resources).
      armor: armour subtracted from each incoming hit.
      damage: damage per hit (0 = fires no shots; a baneling attacks by its burst, ``splash``).
      range: weapon range, measured edge to edge as in SC2.
      cooldown_s: weapon cooldown in game seconds (Normal speed).
      speed: movement speed in world units per game second (Normal speed; 0: a structure or resource).
      radius: unit radius in world units.
      collides: whether the unit takes part in separation (ground units do; the beacon, the shards,
        workers (they walk through each other while harvesting, SC2's "mineral walk") and structures
        do not).
      food: supply used (``player.food_used``).
      sight: sight range (world units; fog of war).
      light: the Light attribute (banelings deal more to it).
      attacker: whether it acquires and chases targets (units with damage, and the baneling).
      splash: (radius, damage, bonus vs Light) of a burst on contact that kills the unit itself.
      min_scan: an idle unit acquires hostile units within max(range + SCAN_MARGIN, min_scan).
      structure: a building (a footprint on the placement grid, no movement).
      footprint: (width, height) in cells on the placement grid (structures and resources).
      cost: (minerals, vespene).
      build_loops: game loops to build (structures) or train (units).
      supply: supply provided (``player.food_cap``).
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
    sight: float = 9.0
    light: bool = False
    attacker: bool | None = None  # None: damage > 0
    splash: tuple[float, float, float] = (0.0, 0.0, 0.0)
    min_scan: float = 0.0
    structure: bool = False
    footprint: tuple[int, int] = (0, 0)
    cost: tuple[int, int] = (0, 0)
    build_loops: int = 0
    supply: int = 0


(MARINE, ROACH, BEACON, SHARD, ZERGLING, BANELING, SCV, COMMAND_CENTER, SUPPLY_DEPOT, BARRACKS, REFINERY,
 MINERAL_FIELD, VESPENE_GEYSER) = range(13)

# Beacon and shard radii are not weapon data: the beacon is drawn with the radius of its scoring
# region (1.25, MoveToBeacon script); a NaturalMinerals shard with 0.5 (its footprint), and a
# marine picks it up when the two discs touch (centre distance <= 0.375 + 0.5). Game data of the
# other units: FACTS section 7 (SC2 5.0 tech tree). The zergling's and the baneling's scan range (5) is
# an engine assumption ([U] in the notes): idle, they acquire a marine within 5, not within weapon range + 1.
# A mineral field is drawn as a disc of radius 1 over its 2 x 1 footprint, a geyser of 1.5 over 3 x 3.
UNITS: tuple[UnitData, ...] = (
    UnitData("Marine", 48, 45.0, 0.0, 6.0, 5.0, 0.8608, 2.25, 0.375, True, 1, light=True,
             cost=(50, 0), build_loops=400),
    UnitData("Roach", 110, 145.0, 1.0, 16.0, 4.0, 2.0, 2.25, 0.5, True, 2),
    UnitData("Beacon_Terran", 317, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.25, False),
    UnitData("NaturalMinerals", 1680, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, False),
    UnitData("Zergling", 105, 35.0, 0.0, 5.0, 0.1, 0.696, 2.953, 0.375, True, 0, sight=8.0, light=True,
             min_scan=5.0),
    UnitData("Baneling", 9, 30.0, 0.0, 0.0, 0.25, 0.0, 2.5, 0.375, True, 0, sight=8.0, attacker=True,
             splash=(2.2, 16.0, 19.0), min_scan=5.0),
    UnitData("SCV", 45, 45.0, 0.0, 5.0, 0.1, 1.5, 2.8125, 0.375, False, 1, sight=8.0, light=True,
             cost=(50, 0), build_loops=272),
    UnitData("CommandCenter", 18, 1500.0, 1.0, 0.0, 0.0, 0.0, 0.0, 2.75, False, 0, sight=11.0, structure=True,
             footprint=(5, 5), cost=(400, 0), build_loops=1600, supply=15),
    UnitData("SupplyDepot", 19, 400.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.25, False, 0, structure=True,
             footprint=(2, 2), cost=(100, 0), build_loops=480, supply=8),
    UnitData("Barracks", 21, 1000.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.8125, False, 0, structure=True,
             footprint=(3, 3), cost=(150, 0), build_loops=1040),
    UnitData("Refinery", 20, 500.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.6875, False, 0, structure=True,
             footprint=(3, 3), cost=(75, 0), build_loops=480),
    UnitData("MineralField", 341, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, False, footprint=(2, 1)),
    UnitData("VespeneGeyser", 342, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.5, False, footprint=(3, 3)),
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
CAN_ATTACK = np.array([u.damage > 0 if u.attacker is None else u.attacker for u in UNITS])  # acquire, chase
FIRES = DAMAGE > 0  # shoot (the baneling acquires and chases, then bursts: SPLASH)
COMBATANT = HP_MAX > 0  # units that can be attacked
FOOD = np.array([u.food for u in UNITS], dtype=np.int32)
KIND_OF_TYPE = {u.type_id: k for k, u in enumerate(UNITS)}
# an idle unit acquires the nearest hostile unit within this (edge to edge; holding position: its range)
SCAN = np.array([max(u.range + SCAN_MARGIN, u.min_scan) for u in UNITS])
SIGHT = np.array([u.sight for u in UNITS])
LIGHT = np.array([u.light for u in UNITS])
SPLASH = np.array([u.splash for u in UNITS])  # (radius, damage, bonus vs Light)
STRUCTURE = np.array([u.structure for u in UNITS])
FOOTPRINT = np.array([u.footprint for u in UNITS], dtype=np.int64)
COST = np.array([u.cost for u in UNITS], dtype=np.int64)
BUILD_LOOPS = np.array([u.build_loops for u in UNITS], dtype=np.int64)
SUPPLY = np.array([u.supply for u in UNITS], dtype=np.int64)
RESOURCE = np.isin(np.arange(len(UNITS)), (MINERAL_FIELD, VESPENE_GEYSER))
WORKER = np.arange(len(UNITS)) == SCV


def hit_damage(attacker_kind, target_kind):
    """Damage of one hit after armour (SC2's minimum of 0.5 per hit)."""
    return np.maximum(DAMAGE[attacker_kind] - ARMOR[target_kind], 0.5)
