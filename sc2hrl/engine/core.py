"""The batched world: many minigame worlds in numpy arrays, advanced together one game loop at a time.

State lives in arrays of shape ``(n_worlds, n_units, ...)`` (unit slots; a dead slot is reused).
The pysc2 facade (:mod:`sc2hrl.engine.sc2env`) drives one world through pysc2 FunctionCalls;
training code drives many through :meth:`BatchedWorld.step` with simple per-world commands.
Per-loop game mechanics are in :mod:`sc2hrl.engine.mechanics`, map rules in
:mod:`sc2hrl.engine.maps`, feature rendering in :mod:`sc2hrl.engine.render_features`.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine import camera, economy, fastforward, fog, mechanics, units
from sc2hrl.engine.maps import get_map
from sc2hrl.engine.render_features import player_relative_screens
from sc2hrl.engine.units import ATTACK_MOVE, ATTACK_UNIT, HOLD, IDLE, MOVE, PATROL  # noqa: F401 - the order kinds, re-exported (actions.py, tests)

QUEUE = 8  # orders per unit

# Simple commands for BatchedWorld.step: (command, x, y) per world, x/y in screen pixels.
NOOP, CMD_MOVE, CMD_ATTACK, CMD_SELECT_ARMY, CMD_STOP, CMD_HOLD = 0, 1, 2, 3, 4, 5
FAST_FORWARD_MAX_WORLDS = 4


class BatchedWorld:
    """``n_worlds`` independent worlds of one minigame, stepped together.

    Args:
      map_name: a registered map ("MoveToBeacon", "CollectMineralShards", "DefeatRoaches",
        "ComplexDomain").
      n_worlds: number of worlds.
      seed: base seed; world ``i`` draws from ``np.random.default_rng([seed, i])``, so a world's
        episodes do not depend on how many worlds run beside it.
      screen_size: size S of the square screens :meth:`screens` renders.
      step_mul: game loops per :meth:`step`.
      episode_loops: episode length in game loops (default: the map's 1920).
      auto_reset: reset a world as soon as its episode ends (its done flag is still reported).
      auto_select: select every own unit at reset and before each step (handy for training).
      fast_forward: advance stretches of plain straight walking in closed form
        (:mod:`sc2hrl.engine.fastforward`; same result as single loops up to float rounding).
    """

    def __init__(self, map_name, n_worlds=1, seed=None, screen_size=64, step_mul=8,
                 episode_loops=None, auto_reset=True, auto_select=False, fast_forward=True):
        self.map = get_map(map_name)
        self.n_worlds = int(n_worlds)
        self.screen_size = int(screen_size)
        self.step_mul = int(step_mul)
        self.episode_loops = int(episode_loops or self.map.episode_loops)
        self.auto_reset = auto_reset
        self.auto_select = auto_select
        # the closed-form stretches know walking and fighting only, not the economy, fog or bursts
        self.fast_forward = fast_forward and not (self.map.economy or self.map.fog or self.map.splash)
        self.box = tuple(float(v) for v in self.map.playable)
        if seed is None:
            seed = int(np.random.SeedSequence().entropy % (2**31))
        self.seed = int(seed)
        self.rngs = [np.random.default_rng([self.seed, i]) for i in range(self.n_worlds)]
        self._episodes = np.zeros(self.n_worlds, dtype=np.int64)
        self._alloc()
        self.reset()

    # ----------------------------------------------------------------- state
    def _alloc(self):
        n, u = self.n_worlds, self.map.max_units
        self.alive = np.zeros((n, u), dtype=bool)
        self.kind = np.zeros((n, u), dtype=np.int64)
        self.alliance = np.zeros((n, u), dtype=np.int64)
        self.pos = np.zeros((n, u, 2))
        self.hp = np.zeros((n, u))
        self.cd = np.zeros((n, u))  # weapon cooldown left, in loops
        self.tag = np.zeros((n, u), dtype=np.int64)
        self.selected = np.zeros((n, u), dtype=bool)
        self.groups = np.zeros((n, 10, u), dtype=bool)
        self.okind = np.zeros((n, u, QUEUE), dtype=np.int64)
        self.opos = np.zeros((n, u, QUEUE, 2))
        self.otgt = np.zeros((n, u, QUEUE), dtype=np.int64)
        self.otag = np.zeros((n, u, QUEUE), dtype=np.int64)
        self.ppos = np.zeros((n, u, 2))  # patrol start point
        self.atgt = np.full((n, u), -1, dtype=np.int64)  # auto-acquired target slot
        self.atag = np.zeros((n, u), dtype=np.int64)
        self.died = np.zeros((n, u), dtype=bool)  # units that died in the last loop
        self.died_kind = np.zeros((n, u), dtype=np.int64)
        self.died_alliance = np.zeros((n, u), dtype=np.int64)
        self.game_loop = np.zeros(n, dtype=np.int64)
        self.score = np.zeros(n, dtype=np.int64)
        self.collected_minerals = np.zeros(n, dtype=np.int64)
        self.damage = np.zeros((n, 2))  # damage the player's units dealt, took (score_by_vital's life)
        self.done = np.zeros(n, dtype=bool)
        self.map_ended = np.zeros(n, dtype=bool)  # ended by the map (time up / all dead)
        self._next_tag = np.ones(n, dtype=np.int64)
        self.camera = np.tile(np.asarray(self.map.camera_start, float), (n, 1))  # per world: its centre
        self.visibility = np.zeros((n, camera.MAP_SIZE, camera.MAP_SIZE), dtype=np.uint8)  # fog: 0/1/2 per cell
        economy.alloc(self)
        self.map_state = self.map.alloc_state(n)

    def reset(self, worlds=None):
        """Start new episodes in ``worlds`` (indices or a bool mask; default all)."""
        idx = np.arange(self.n_worlds) if worlds is None else np.asarray(worlds)
        if idx.dtype == bool:
            idx = np.nonzero(idx)[0]
        for w in idx:
            self._clear_world(w)
            self._episodes[w] += 1
            self.map.spawn(self, int(w))
        if self.map.fog and len(idx):
            fog.update(self, np.isin(np.arange(self.n_worlds), idx))
        if self.auto_select:
            self.select_army_all()

    def _clear_world(self, w):
        for arr in (self.alive, self.selected, self.groups, self.okind, self.died):
            arr[w] = False if arr.dtype == bool else 0
        self.atgt[w] = -1
        self.game_loop[w] = 0
        self.score[w] = 0
        self.collected_minerals[w] = 0
        self.damage[w] = 0.0
        self.done[w] = False
        self.map_ended[w] = False
        self.camera[w] = self.map.camera_start
        self.visibility[w] = 0 if self.map.fog else 2
        economy.clear(self, w)

    def add_unit(self, w, kind, alliance, x, y, hp=None):
        """Create a unit in the first free slot of world ``w``; returns the slot."""
        free = np.nonzero(~self.alive[w])[0]
        if free.size == 0:
            raise RuntimeError(f"{self.map.name}: more than {self.map.max_units} units")
        s = free[0]
        self.alive[w, s] = True
        self.kind[w, s] = kind
        self.alliance[w, s] = alliance
        self.pos[w, s] = camera.clamp_to_playable(np.array([x, y], dtype=float), units.RADIUS[kind], self.box)
        self.hp[w, s] = units.HP_MAX[kind] if hp is None else hp
        self.cd[w, s] = 0.0
        self.selected[w, s] = False
        self.groups[w, :, s] = False
        self.okind[w, s] = IDLE
        self.atgt[w, s] = -1
        self.tag[w, s] = self._next_tag[w]
        self._next_tag[w] += 1
        self._clear_economy(w, s)
        if units.RESOURCE[kind]:
            self.amount[w, s] = economy.MINERAL_AMOUNT if kind == units.MINERAL_FIELD else economy.GEYSER_AMOUNT
        return s

    def _clear_economy(self, w, s):
        """A new unit in slot ``s`` inherits nothing of the slot's last unit."""
        for a in (self.carry, self.phase, self.timer, self.amount, self.qprog):
            a[w, s] = 0
        self.carry_gas[w, s] = self.has_rally[w, s] = self.spawned[w, s] = False
        self.occupant[w, s] = self.builder[w, s] = self.rally_target[w, s] = -1
        self.queue[w, s] = -1
        self.progress[w, s] = 1.0

    def remove_unit(self, w, s):
        """Remove a unit without a death (map scripts' ``UnitRemove``)."""
        self.alive[w, s] = False
        self.selected[w, s] = False
        self.groups[w, :, s] = False
        self.okind[w, s] = IDLE

    def renew_unit(self, w, s):
        """Give a unit a new identity (the scripts re-create units): new tag, no orders, no groups."""
        self.tag[w, s] = self._next_tag[w]
        self._next_tag[w] += 1
        self.okind[w, s] = IDLE
        self.atgt[w, s] = -1
        self.selected[w, s] = False
        self.groups[w, :, s] = False

    def own_army(self):
        """Mask (n_worlds, n_units) of alive own army units (units that move and are no workers:
        pysc2's select_army)."""
        return self.own_mobile() & ~units.WORKER[self.kind]

    def own_mobile(self):
        """Mask (n_worlds, n_units) of alive own units that can take move orders (workers included)."""
        return self.alive & (self.alliance == units.SELF) & (units.SPEED[self.kind] > 0)

    def select_army_all(self, worlds=None):
        """Select all own army units (in ``worlds``, a bool mask; default all)."""
        army = self.own_army()
        if worlds is None:
            self.selected[:] = army
        else:
            self.selected[worlds] = army[worlds]

    # ---------------------------------------------------------------- orders
    def issue(self, w, mask, kind, point=None, target=-1, queued=False):
        """Give order ``kind`` to the own movable units of world ``w`` in ``mask`` (n_units bool).

        ``point`` is a world (x, y) for MOVE/ATTACK_MOVE/PATROL; ``target`` a unit slot for
        ATTACK_UNIT. ``queued`` appends to each unit's queue (dropped when the queue is full);
        otherwise the queue is replaced. STOP is ``kind=IDLE`` with ``queued=False``.
        """
        mask = mask & self.own_mobile()[w]
        if not mask.any():
            return
        pt = np.zeros(2) if point is None else np.asarray(point, dtype=float)
        # A point off the playable region: the unit walks to the nearest reachable point.
        pt = camera.clamp_to_playable(pt.copy(), units.RADIUS[units.MARINE], self.box)
        for s in np.nonzero(mask)[0]:
            if queued and kind != IDLE:
                free = np.nonzero(self.okind[w, s] == IDLE)[0]
                if free.size == 0:
                    continue
                q = free[0]
            else:
                self.okind[w, s] = IDLE
                self.atgt[w, s] = -1
                q = 0
            if kind == IDLE:
                continue
            self.okind[w, s, q] = kind
            self.opos[w, s, q] = pt
            self.otgt[w, s, q] = max(target, 0)
            self.otag[w, s, q] = self.tag[w, target] if target >= 0 else 0
            if kind == PATROL and q == 0:
                self.ppos[w, s] = self.pos[w, s]

    def unit_at(self, w, point, own_only=False, tolerance=0.0):
        """Slot of the alive unit (not neutral) whose disc holds ``point``; -1 if none."""
        d = np.linalg.norm(self.pos[w] - np.asarray(point, dtype=float), axis=1)
        ok = self.alive[w] & (self.alliance[w] != units.NEUTRAL)
        if own_only:
            ok &= self.alliance[w] == units.SELF
        ok &= d <= units.RADIUS[self.kind[w]] + tolerance
        if not ok.any():
            return -1
        return int(np.argmin(np.where(ok, d, np.inf)))

    # ------------------------------------------------------------------ time
    def advance(self, n_loops, worlds=None):
        """Advance every running world (of ``worlds``, a bool mask; default all) ``n_loops`` game
        loops (worlds that end stop there); the others keep their state and game loop."""
        end = min(self.episode_loops, self.map.episode_loops)
        running = ~self.done if worlds is None else ~self.done & np.asarray(worlds, bool)
        i, n_loops, tried = 0, int(n_loops), False
        while i < n_loops:
            if not running.any():
                return
            # Loops until the first running world's timer runs out: until then only the map's
            # own end condition (all marines dead: only after a death) can end an episode.
            timer = int((end - self.game_loop[running]).min())
            if mechanics.is_static(self, running) and not (self.map.economy and economy.busy(self, running)):
                # Nothing moves or fights, so every loop of the stretch sees the same state: run
                # the triggers once; if none fired, jump to the end of the step (same result).
                before = self.score.copy()
                self.map.on_loop(self, running)
                self.game_loop[running] += 1
                i += 1
                if (self.score != before).any() or timer <= 1:
                    running = self._end_episodes(running)
                    continue
                self.game_loop[running] = np.minimum(self.game_loop[running] + (n_loops - i), end)
                self._end_episodes(running)
                return
            # Closed-form stretches pay off for few worlds (the facade); with many, some world
            # is almost always about to arrive or trigger. One try per call: the rest of it.
            k = min(n_loops - i, timer)
            if (self.fast_forward and not tried and k >= 2
                    and running.sum() <= FAST_FORWARD_MAX_WORLDS):
                tried = True
                jumped = fastforward.can_jump(self, running, k)
            else:
                jumped = False
            if jumped:
                fastforward.jump(self, running, k)
                i += k
                if timer <= k:
                    running = self._end_episodes(running)
                continue
            mechanics.advance_loop(self, running)
            if self.map.economy:
                economy.step(self, running)
                economy.place_arrived(self, running)
            self.map.on_loop(self, running)
            self.game_loop[running] += 1
            i += 1
            if timer <= 1 or (self.map.can_end and self.died.any()):
                running = self._end_episodes(running)

    def _end_episodes(self, running):
        """Flag the running worlds whose episode is over; returns the worlds still running."""
        map_over = self.game_loop >= self.map.episode_loops
        if self.map.can_end:
            map_over |= self.map.is_over(self)
        map_over &= running
        self.map_ended |= map_over
        self.done |= map_over | (running & (self.game_loop >= self.episode_loops))
        return running & ~self.done

    def observe_fog(self, worlds=None):
        """Bring the visibility of ``worlds`` (bool mask; None: all) up to date (maps with fog of war;
        the fog is updated once per agent step, when the observation is made: see docs/engine.md)."""
        if self.map.fog:
            fog.update(self, np.ones(self.n_worlds, bool) if worlds is None else np.asarray(worlds, bool))

    def step(self, commands):
        """One agent step in every world: apply ``commands``, advance ``step_mul`` loops.

        Args:
          commands: int array (n_worlds, 3) of ``(command, x, y)``; command is NOOP, CMD_MOVE
            (move the selected units to screen pixel (x, y)), CMD_ATTACK (attack the unit under
            the pixel, or attack-move there), CMD_SELECT_ARMY, CMD_STOP or CMD_HOLD.

        Returns:
          ``(rewards, dones)``: float32 (n_worlds,) score change and bool (n_worlds,) episode ends.
          With ``auto_reset`` the ended worlds are already reset when this returns.
        """
        if self.auto_select:
            self.select_army_all()
        mechanics.apply_commands(self, np.asarray(commands, dtype=np.int64))
        before = self.score.copy()
        self.advance(self.step_mul)
        self.observe_fog()
        rewards = (self.score - before).astype(np.float32)
        dones = self.done.copy()
        if self.auto_reset and dones.any():
            self.reset(np.nonzero(dones)[0])
        return rewards, dones

    def screens(self):
        """player_relative screens (n_worlds, S, S) uint8 (0 none, 1 self, 3 neutral, 4 enemy)."""
        return player_relative_screens(self, self.screen_size)
