"""Scripted pysc2 agents for the four SC2LE minigames that pysc2 has none for.

Each is a ``pysc2.agents.base_agent.BaseAgent``: it reads only what pysc2 observes (the feature
layers, ``feature_units``, ``player``, ``available_actions``) and answers one ``FunctionCall`` a step,
so it runs through pysc2's ``run_loop`` on the embedded engine and on the real game alike
(``use_feature_units=True``). ``benchmarks/engine_fidelity.py`` runs them beside pysc2's own scripts:
their scores say whether the mechanics the maps need (splash, fog and camera, the economy) hold.

- :class:`FindAndDefeatZerglingsScript`: the army attack-moves along a tour of the region on the
  minimap, the camera follows it, visible zerglings are fired at (the nearest first);
- :class:`DefeatZerglingsAndBanelingsScript`: at each wave the marines are split one by one (no two
  within a baneling's burst radius), then the squad focuses fire on the nearest baneling, then on the
  weakest zergling;
- :class:`CollectMineralsAndGasScript`: idle workers to the least-worked mineral field, SCVs trained
  without pause, supply depots ahead of the supply cap, two refineries with three workers each;
- :class:`BuildMarinesScript`: SCVs to 16, supply depots ahead of the cap, Barracks up to five, each
  training Marines without pause.
"""

from __future__ import annotations

import numpy as np
from pysc2.agents import base_agent
from pysc2.lib import actions
from pysc2.lib import features as F

FU = F.FeatureUnit
FN = actions.FUNCTIONS
SELF, NEUTRAL, ENEMY = 1, 3, 4
MARINE, ZERGLING, BANELING, SCV, COMMAND_CENTER = 48, 105, 9, 45, 18
SUPPLY_DEPOT, BARRACKS, REFINERY, MINERAL_FIELD, VESPENE_GEYSER = 19, 21, 20, 341, 342
MINERAL_TYPES = (341, 483, 146, 147, 884, 885, 665, 666, 796, 797, 1961)  # the field variants of the game
NO_OP = FN.no_op()
GATHERING = int(actions.RAW_ABILITY_ID_TO_FUNC_ID[3666])  # feature_units' order_id of a worker harvesting


def units_of(obs, alliance=None, types=None) -> np.ndarray:
    """``feature_units`` rows of ``alliance`` and unit ``types``."""
    u = np.asarray(obs.observation["feature_units"])
    if not len(u):
        return u.reshape(0, len(FU))
    keep = np.ones(len(u), bool)
    if alliance is not None:
        keep &= u[:, FU.alliance] == alliance
    if types is not None:
        keep &= np.isin(u[:, FU.unit_type], np.atleast_1d(types))
    return u[keep]


def xy(row) -> list[int]:
    return [int(row[FU.x]), int(row[FU.y])]


def clip(point, size) -> list[int]:
    return [int(np.clip(point[0], 0, size - 1)), int(np.clip(point[1], 0, size - 1))]


def available(obs, function) -> bool:
    return function.id in obs.observation["available_actions"]


class _Script(base_agent.BaseAgent):
    def setup(self, obs_spec, action_spec):
        super().setup(obs_spec, action_spec)
        self.size = int(obs_spec["feature_screen"][-1])
        self.minimap = int(obs_spec["feature_minimap"][-1])


class FindAndDefeatZerglingsScript(_Script):
    """Tour the region (the minimap's waypoints), the camera on the army, fire at what is seen."""

    # world points of a tour of the playable region (10, 12)-(54, 44), 6 units inside its edge
    TOUR = ((16, 18), (16, 38), (32, 38), (48, 38), (48, 18), (32, 18), (32, 28))

    def reset(self):
        super().reset()
        self.leg, self.turn = 0, 0

    def step(self, obs):
        super().step(obs)
        self.turn += 1
        if not available(obs, FN.Attack_screen):
            return FN.select_army("select") if available(obs, FN.select_army) else NO_OP
        own = units_of(obs, SELF)
        enemies = units_of(obs, ENEMY)
        if len(enemies) and len(own):
            centre = own[:, [FU.x, FU.y]].mean(axis=0)
            d = np.hypot(*(enemies[:, [FU.x, FU.y]] - centre).T)
            return FN.Attack_screen("now", clip(xy(enemies[np.argmin(d)]), self.size))
        mini = np.asarray(obs.observation["feature_minimap"][F.MINIMAP_FEATURES.player_relative.index])
        ys, xs = np.nonzero(mini == SELF)
        if not len(xs):
            return NO_OP
        army = np.array([xs.mean(), ys.mean()])
        scale = self.minimap / 64.0
        goal = np.array([self.TOUR[self.leg][0], 64 - self.TOUR[self.leg][1]]) * scale
        if np.hypot(*(army - goal)) < 3 * scale:
            self.leg = (self.leg + 1) % len(self.TOUR)
        if self.turn % 2:  # every other step the camera goes to the army: the screen shows what it meets
            return FN.move_camera(clip(army, self.minimap))
        return FN.Attack_minimap("now", clip(goal, self.minimap))


class DefeatZerglingsAndBanelingsScript(_Script):
    """Split the marines at each wave, then focus fire: the nearest baneling, then the weakest zergling."""

    SPACING = 2.6  # world units between split marines: more than a burst's radius (2.2)

    def reset(self):
        super().reset()
        self.plan = []

    def _wave_started(self, marines, enemies) -> bool:
        """A fresh wave: the marines stand in their line (x within one unit) and the enemy is full."""
        if len(enemies) < 10 or len(marines) < 2:
            return False
        return np.ptp(marines[:, FU.x]) <= 2

    def _split(self, marines, enemies):
        """(select_point pixel, move pixel) per marine: a grid of SPACING around the line, on the side
        away from the enemy."""
        px = self.size / 24.0
        centre = marines[:, [FU.x, FU.y]].mean(axis=0)
        away = np.sign(centre[0] - enemies[:, FU.x].mean()) or 1.0
        n = len(marines)
        cols = int(np.ceil(np.sqrt(n)))
        order = np.argsort(marines[:, FU.y])
        plan = []
        for i, k in enumerate(order):
            r, c = divmod(i, cols)
            target = centre + px * self.SPACING * np.array([away * c, r - (n // cols) / 2])
            plan.append((xy(marines[k]), clip(target, self.size)))
        return plan

    def step(self, obs):
        super().step(obs)
        marines = units_of(obs, SELF, MARINE)
        enemies = units_of(obs, ENEMY)
        if self._wave_started(marines, enemies) and not self.plan:
            self.plan = [c for pair in self._split(marines, enemies) for c in (("select", pair[0]), ("move", pair[1]))]
        while self.plan:
            what, point = self.plan.pop(0)
            if what == "select":
                return FN.select_point("select", point)
            if available(obs, FN.Move_screen):
                return FN.Move_screen("now", point)
        if not available(obs, FN.Attack_screen) or len(units_of(obs, SELF)) > (obs.observation["single_select"].shape[0]
                                                                             + obs.observation["multi_select"].shape[0]):
            return FN.select_army("select") if available(obs, FN.select_army) else NO_OP
        if not len(enemies) or not len(marines):
            return NO_OP
        centre = marines[:, [FU.x, FU.y]].mean(axis=0)
        banes = enemies[enemies[:, FU.unit_type] == BANELING]
        if len(banes):
            target = banes[np.argmin(np.hypot(*(banes[:, [FU.x, FU.y]] - centre).T))]
        else:
            target = enemies[np.argmin(enemies[:, FU.health] + 0.01 * np.hypot(*(enemies[:, [FU.x, FU.y]] - centre).T))]
        return FN.Attack_screen("now", clip(xy(target), self.size))


def free_spot(obs, cells: int, anchor, size: int):
    """A screen pixel where a footprint of ``cells`` x ``cells`` fits on ``buildable`` pixels, with half a
    free cell around it, nearest to ``anchor`` (pixels); None when there is none."""
    layer = (np.asarray(obs.observation["feature_screen"][F.SCREEN_FEATURES.buildable.index]) > 0).astype(np.int64)
    px = size / 24.0
    half = int(np.ceil((cells / 2 + 0.5) * px))
    h, w = layer.shape
    table = np.zeros((h + 1, w + 1), np.int64)  # summed-area table: each window's sum in four lookups
    table[1:, 1:] = layer.cumsum(axis=0).cumsum(axis=1)
    ys, xs = np.mgrid[half:h - half, half:w - half]
    sums = (table[ys + half, xs + half] - table[ys - half, xs + half] - table[ys + half, xs - half]
            + table[ys - half, xs - half])
    ok = sums == (2 * half) ** 2
    if not ok.any():
        return None
    d = np.where(ok, np.hypot(xs - anchor[0], ys - anchor[1]), np.inf)
    i = int(np.argmin(d))
    return [int(xs.flat[i]), int(ys.flat[i])]


class _Economy(_Script):
    """What the economy scripts share: selecting a building, a worker, and building with it. A step
    sends the queued call, else (with a Command Center) an idle worker to gather, else what the
    script's ``plan(obs, player, command_centers, anchor)`` decides; ``anchor`` is the build site
    ``ANCHOR_CELLS`` cells east of the Command Center, away from the fields."""

    ANCHOR_CELLS = 6

    def step(self, obs):
        super().step(obs)
        call = self._pop(obs)
        if call is not None:
            return call
        cc = units_of(obs, SELF, COMMAND_CENTER)
        if not len(cc):
            return NO_OP
        if self.send_idle(obs):
            return self._pop(obs) or NO_OP
        anchor = [xy(cc[0])[0] + int(2.6 * self.ANCHOR_CELLS), xy(cc[0])[1]]
        return self.plan(obs, obs.observation["player"], cc, anchor)

    def plan(self, obs, p, cc, anchor):
        raise NotImplementedError

    def reset(self):
        super().reset()
        self.pending = []  # the calls queued for the next steps (a selection, then its order)

    def _busy(self):
        return bool(self.pending)

    def _queue(self, *calls):
        self.pending.extend(calls)

    def _pop(self, obs):
        while self.pending:
            call = self.pending.pop(0)
            if call.function in obs.observation["available_actions"]:
                return call
        return None

    def gathering_worker(self, obs):
        """A harvesting worker (not building) nearest to a mineral field, so not one of a refinery's;
        else any worker."""
        scvs = units_of(obs, SELF, SCV)
        if not len(scvs):
            return None
        harvesting = scvs[scvs[:, FU.order_id_0] == GATHERING]
        fields = units_of(obs, None, MINERAL_TYPES)
        if not len(harvesting) or not len(fields):
            return harvesting[0] if len(harvesting) else scvs[0]
        d = np.hypot(harvesting[:, None, FU.x] - fields[None, :, FU.x], harvesting[:, None, FU.y] - fields[None, :, FU.y])
        return harvesting[np.argmin(d.min(axis=1))]

    def least_worked(self, obs, types, limit):
        """The resource of ``types`` with the fewest assigned harvesters (< ``limit``), or None."""
        res = units_of(obs, None, types)
        if not len(res):
            return None
        res = res[res[:, FU.assigned_harvesters] < limit] if types != MINERAL_TYPES else res
        if not len(res):
            return None
        return res[np.argmin(res[:, FU.assigned_harvesters])]

    def build(self, obs, function, cells, anchor):
        spot = free_spot(obs, cells, anchor, self.size)
        worker = self.gathering_worker(obs)
        if spot is None or worker is None:
            return False
        self._queue(FN.select_point("select", xy(worker)), function("now", spot))
        field = self.least_worked(obs, MINERAL_TYPES, 3)
        if field is not None:
            self._queue(FN.Harvest_Gather_screen("queued", xy(field)))
        return True

    def send_idle(self, obs):
        if not available(obs, FN.select_idle_worker):
            return False
        field = self.least_worked(obs, MINERAL_TYPES, 3)
        if field is None:
            return False
        self._queue(FN.select_idle_worker("select"), FN.Harvest_Gather_screen("now", xy(field)))
        return True

    def train(self, obs, building_type, function, max_queue=2):
        p = obs.observation["player"]
        if p.food_used + 1 > p.food_cap or p.minerals < 50:
            return False
        buildings = units_of(obs, SELF, building_type)
        buildings = buildings[buildings[:, FU.build_progress] >= 100]
        if not len(buildings):
            return False
        b = buildings[np.argmin(buildings[:, FU.order_length])]
        if b[FU.order_length] >= max_queue:
            return False
        self._queue(FN.select_point("select", xy(b)), function("now"))
        return True

    def supply_needed(self, obs, margin):
        p = obs.observation["player"]
        building = units_of(obs, SELF, SUPPLY_DEPOT)
        under_way = len(building) and (building[:, FU.build_progress] < 100).any()
        return p.food_cap < 200 and p.food_cap - p.food_used <= margin and not under_way


class CollectMineralsAndGasScript(_Economy):
    """Saturate the minerals, train SCVs without pause, depots ahead of the cap, two refineries of three."""

    def plan(self, obs, p, cc, anchor):
        if self.supply_needed(obs, 3) and p.minerals >= 100 and self.build(obs, FN.Build_SupplyDepot_screen, 2, anchor):
            return self._pop(obs) or NO_OP
        refineries = units_of(obs, SELF, REFINERY)
        if len(refineries) < 2 and p.food_workers >= 14 and p.minerals >= 75:
            geysers = units_of(obs, NEUTRAL, VESPENE_GEYSER)
            taken = {tuple(xy(r)) for r in refineries}
            home = [g for g in geysers if tuple(xy(g)) not in taken]
            worker = self.gathering_worker(obs)
            if home and worker is not None:
                g = min(home, key=lambda g: np.hypot(g[FU.x] - cc[0][FU.x], g[FU.y] - cc[0][FU.y]))
                self._queue(FN.select_point("select", xy(worker)), FN.Build_Refinery_screen("now", xy(g)))
                return self._pop(obs) or NO_OP
        if p.food_workers < 22 and self.train(obs, COMMAND_CENTER, FN.Train_SCV_quick):
            return self._pop(obs) or NO_OP
        done = refineries[refineries[:, FU.build_progress] >= 100] if len(refineries) else refineries
        for r in done:
            if r[FU.assigned_harvesters] < 3:
                worker = self.gathering_worker(obs)
                if worker is not None:
                    self._queue(FN.select_point("select", xy(worker)), FN.Harvest_Gather_screen("now", xy(r)))
                    return self._pop(obs) or NO_OP
        return NO_OP


class BuildMarinesScript(_Economy):
    """SCVs to 16, depots ahead of the cap, Barracks up to five, each training Marines without pause."""

    MAX_BARRACKS = 5
    ANCHOR_CELLS = 7

    def plan(self, obs, p, cc, anchor):
        margin = 2 + 2 * len(units_of(obs, SELF, BARRACKS))
        if self.supply_needed(obs, margin) and p.minerals >= 100 and \
                self.build(obs, FN.Build_SupplyDepot_screen, 2, anchor):
            return self._pop(obs) or NO_OP
        barracks = units_of(obs, SELF, BARRACKS)
        if len(barracks) < self.MAX_BARRACKS and p.minerals >= 150 and available_by_tech(obs) and \
                self.build(obs, FN.Build_Barracks_screen, 3, anchor):
            return self._pop(obs) or NO_OP
        if p.minerals >= 50 and self.train(obs, BARRACKS, FN.Train_Marine_quick):
            return self._pop(obs) or NO_OP
        if p.food_workers < 16 and p.minerals >= 50 and self.train(obs, COMMAND_CENTER, FN.Train_SCV_quick, 1):
            return self._pop(obs) or NO_OP
        return NO_OP


def available_by_tech(obs) -> bool:
    """A Barracks needs a finished Supply Depot (the tech tree)."""
    depots = units_of(obs, SELF, SUPPLY_DEPOT)
    return bool(len(depots) and (depots[:, FU.build_progress] >= 100).any())


SCRIPTS = {"FindAndDefeatZerglings": FindAndDefeatZerglingsScript,
           "DefeatZerglingsAndBanelings": DefeatZerglingsAndBanelingsScript,
           "CollectMineralsAndGas": CollectMineralsAndGasScript, "BuildMarines": BuildMarinesScript}
