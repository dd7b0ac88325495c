"""Discrete action spaces of :class:`~sc2hrl.envs.minigame.MinigameEnv`.

An action space maps a discrete index to one screen target ``(x, y)`` of a pysc2 function
(``Move_screen`` by default, ``Attack_screen`` on DefeatRoaches); every target is a playable
pixel (:class:`~sc2hrl.envs.observations.ScreenGeometry`). Selection is the env's job: it
issues ``select_army`` first whenever the function is not available, so every index is valid.

- :class:`CompassActions`: 4 moves (up, right, down, left) of ``length`` pixels from the
  army's centre, clamped to the playable area (the report's compass agent); ``directions=8``
  adds the diagonals (up-right, down-right, down-left, up-left), of the same length.
- :class:`GridActions`: ``rows x cols`` cells over the playable area, the target is the cell's
  centre (the report's grid agent: 84 x 64 and 20 x 20). Index ``r * cols + c``, row 0 on top;
  with ``noop=true`` one more action, index ``rows * cols``, issues nothing, so the army keeps its
  current order (on DefeatRoaches: keeps firing at the roach it was sent at); with ``retreat=true``
  one more after it, a Move_screen of ``retreat_length`` pixels from the army's centre away from the
  enemies' centre (along the wall where that leaves the playable area): the step back of a
  stutter-stepping squad (the ``weapon`` channel shows when its weapons are ready).
- :class:`ScreenActions`: every playable pixel (a grid of the playable pixel rectangle).

Beside its targets a space says how its commands reach the units (``per_unit``: one own unit in
turn takes each command; ``unit_commands``: some indices command that unit alone) and which of its
actions the observation rules out (``mask_own_cell``, ``mask_off_objective``: ``sc2hrl.envs.masks``).
The ``action_space`` config options that build and install them are in ``sc2hrl.envs.options``.
"""

from __future__ import annotations

import math

import numpy as np

from sc2hrl.engine.functions import SCREEN_FUNCTIONS
from sc2hrl.engine.units import ENEMY
from sc2hrl.envs.observations import PLAYER_RELATIVE, ScreenGeometry

DIRECTIONS = ((0, -1), (1, 0), (0, 1), (-1, 0))  # up, right, down, left (screen y grows down)
_D = math.sqrt(0.5)
DIAGONALS = ((_D, -_D), (_D, _D), (-_D, _D), (-_D, -_D))  # up-right, down-right, down-left, up-left


class ActionSpace:
    """Base: ``bind(geometry)``, then ``n`` actions and ``target(index, army_xy) -> (x, y) | None``.

    ``needs_army``: whether :meth:`target` reads ``army_xy`` (the batched env finds the army on
    screen only for the parts that need it); ``needs_enemies``: whether it reads ``enemy_xy``, the
    centre of the enemies on screen (the envs find it only then; it is None otherwise);
    ``needs_screen``: whether it reads ``screen``, the feature screen the action is chosen on.
    """

    needs_army = True
    needs_enemies = False
    needs_screen = False
    # whether some indices command the own unit in turn alone (TargetActions' unit_commands)
    unit_commands = False
    # whether every command goes to one own unit, the units taking turns in the order of their tags
    per_unit = False
    # the actions the observation rules out (sc2hrl.envs.masks): the army's (or the unit in turn's)
    # own cells; every cell that does not hold the objective
    mask_own_cell = False
    mask_off_objective = False

    def __init__(self, function: str = "Move_screen"):
        if function not in SCREEN_FUNCTIONS:
            raise ValueError(f"action_space.function: unknown {function!r}, choose one of {sorted(SCREEN_FUNCTIONS)}")
        self.function = function
        self.function_id = SCREEN_FUNCTIONS[function]
        self.geometry = ScreenGeometry()

    def bind(self, geometry: ScreenGeometry) -> ActionSpace:
        """Use the playable area of this screen geometry."""
        self.geometry = geometry
        return self

    @property
    def n(self) -> int:
        raise NotImplementedError

    def target(self, index: int, army_xy, enemy_xy=None, screen=None) -> tuple[int, int] | None:
        """The playable pixel the action aims at, or None (no-op: no army on screen)."""
        raise NotImplementedError

    def function_of(self, index: int) -> int:
        """The pysc2 function id action ``index`` calls (one function for the whole space here;
        :class:`~sc2hrl.envs.target_actions.TargetActions` varies it per index)."""
        return self.function_id

    def action_for(self, army_xy, goal_xy) -> int:
        """The index that best moves the army from ``army_xy`` towards ``goal_xy`` (for experts)."""
        raise NotImplementedError

    def is_unit(self, index: int) -> bool:
        """Whether action ``index`` commands the unit in turn alone (only with ``unit_commands``)."""
        return False


class CompassActions(ActionSpace):
    """Moves of ``length`` screen pixels from the army's centre: up, right, down, left and, with
    ``directions=8``, up-right, down-right, down-left, up-left (unit vectors times ``length``).

    With 4 moves the army walks a Manhattan path, on average ``E[1 / (|cos| + |sin|)]`` = 0.79
    of the straight line's speed towards a uniformly placed target; the diagonals lift that to
    about 0.95.
    """

    def __init__(self, length: float = 8.0, function: str = "Move_screen", directions: int = 4):
        super().__init__(function)
        if length <= 0:
            raise ValueError(f"action_space.length must be > 0, got {length}")
        if directions not in (4, 8):
            raise ValueError(f"action_space.directions must be 4 or 8, got {directions}")
        self.length = float(length)
        self.directions = DIRECTIONS + (DIAGONALS if directions == 8 else ())

    @property
    def n(self) -> int:
        return len(self.directions)

    def target(self, index, army_xy, enemy_xy=None, screen=None):
        if army_xy is None:
            return None
        dx, dy = self.directions[int(index)]
        return self.geometry.clamp(army_xy[0] + dx * self.length, army_xy[1] + dy * self.length)

    def action_for(self, army_xy, goal_xy):
        if army_xy is None or goal_xy is None:
            return 0
        d = np.asarray(goal_xy, float) - np.asarray(army_xy, float)
        return int(np.argmax([dx * d[0] + dy * d[1] for dx, dy in self.directions]))


class GridActions(ActionSpace):
    """``rows x cols`` Move_screen (or Attack_screen) targets, the centres of grid cells; with
    ``noop`` one more action that issues no command (pysc2's ``no_op``: the current order goes on);
    with ``retreat`` a last one, Move_screen ``retreat_length`` pixels away from the enemies.

    ``snap`` (Attack_screen only): a click lands on the enemy pixel of the screen nearest to its
    cell's centre, where one lies within a cell's larger side of it, instead of the centre: an order
    on that unit rather than an attack-move onto the ground beside it. A roach's pixels fall into one
    to four cells of a pooled observation and of this grid, whose edges differ, so the cell whose
    click lands on the roach is not one an observation can tell; with ``snap`` each of them does."""

    needs_army = False  # a cell is a fixed pixel wherever the army stands

    def __init__(self, rows: int = 20, cols: int = 20, function: str = "Move_screen", noop: bool = False,
                 retreat: bool = False, retreat_length: float = 8.0, snap: bool = False):
        super().__init__(function)
        if rows < 1 or cols < 1:
            raise ValueError(f"action_space: rows and cols must be >= 1, got {rows}x{cols}")
        if retreat and retreat_length <= 0:
            raise ValueError(f"action_space.retreat_length must be > 0 pixels, got {retreat_length}")
        if snap and function != "Attack_screen":
            raise ValueError(f"action_space.snap_to_enemy lands Attack_screen clicks on an enemy; function is {function}")
        self.rows, self.cols = int(rows), int(cols)
        self.noop, self.retreat, self.retreat_length = bool(noop), bool(retreat), float(retreat_length)
        self.snap = self.needs_screen = bool(snap)
        # the retreat's target moves with the army and away from the enemies: the envs find both
        self.needs_enemies = self.retreat
        self.retreat_index = self.rows * self.cols + self.noop if self.retreat else None
        self._targets: list[tuple[int, int]] | None = None

    def bind(self, geometry: ScreenGeometry) -> GridActions:
        self._targets = None  # the cells' pixels depend on the geometry
        return super().bind(geometry)

    @property
    def n(self) -> int:
        return self.rows * self.cols + self.noop + self.retreat

    def function_of(self, index):
        return SCREEN_FUNCTIONS["Move_screen"] if int(index) == self.retreat_index else self.function_id

    def cell_center(self, index: int) -> tuple[float, float]:
        """Continuous screen point at the centre of cell ``index`` (row-major, row 0 on top)."""
        r, c = divmod(int(index), self.cols)
        x0, y0, x1, y1 = self._area()
        return x0 + (c + 0.5) * (x1 - x0) / self.cols, y0 + (r + 0.5) * (y1 - y0) / self.rows

    def _area(self):
        """The pixel rectangle the grid covers (the playable pixels, as continuous edges)."""
        x_min, y_min, x_max, y_max = self.geometry.pixel_box
        return x_min, y_min, x_max + 1, y_max + 1

    def target(self, index, army_xy, enemy_xy=None, screen=None):
        if int(index) == self.retreat_index:
            return self.retreat_target(army_xy, enemy_xy)
        if self._targets is None:  # one table per geometry: the batched env asks 64 times a step
            cells = [self.geometry.clamp(*self.cell_center(i)) for i in range(self.rows * self.cols)]
            self._targets = cells + [None] * (self.noop + self.retreat)  # None: the env sends no_op
        point = self._targets[int(index)]
        if self.snap and point is not None and screen is not None:
            return self.snapped(int(index), screen) or point
        return point

    def snapped(self, index: int, screen) -> tuple[int, int] | None:
        """``snap``: the enemy pixel of ``screen`` (pysc2 feature layers, (C, S, S)) nearest to the centre
        of cell ``index``, within a cell's larger side; None where there is none."""
        ys, xs = np.nonzero(np.asarray(screen)[PLAYER_RELATIVE] == ENEMY)
        if not len(xs):
            return None
        cx, cy = self.cell_center(index)
        d = np.hypot(xs + 0.5 - cx, ys + 0.5 - cy)
        k = int(np.argmin(d))
        x0, y0, x1, y1 = self._area()
        reach = max((x1 - x0) / self.cols, (y1 - y0) / self.rows)
        return (int(xs[k]), int(ys[k])) if d[k] <= reach else None

    def retreat_target(self, army_xy, enemy_xy) -> tuple[int, int] | None:
        """The pixel ``retreat_length`` from the army's centre straight away from the enemies' centre;
        where that leaves the playable area (less half a world unit), the same length along the wall in
        the direction of the part of "away" that stays inside (its full length on that side when little
        does; out of a corner towards the area's centre). None (no command) without an army or an enemy on screen."""
        if army_xy is None or enemy_xy is None:
            return None
        army = np.asarray(army_xy, float)
        away = army - np.asarray(enemy_xy, float)
        norm = float(np.hypot(*away))
        if norm < 1e-9:
            return None
        away /= norm
        x0, y0, x1, y1 = self.geometry.edges
        wall = 0.5 * self.geometry.size / self.geometry.width  # half a world unit, in pixels
        lo, hi = np.array([x0 + wall, y0 + wall]), np.array([x1 - wall, y1 - wall])
        goal = army + self.retreat_length * away
        out = (goal < lo) | (goal > hi)
        if out.any():  # at the wall: along it, keeping the part of "away" that stays inside
            along = np.where(out, 0.0, away)
            if np.hypot(*along) < 0.3:  # almost straight at the wall: along it, on the side "away" leans to
                toward = (lo + hi) / 2 - army  # (towards the area's centre where it leans to neither)
                side = np.where(np.abs(away) > 1e-3, np.sign(away), np.where(toward < 0, -1.0, 1.0))
                along = np.where(out, 0.0, side)
                if not along.any():  # a corner: along the wall of the smaller part of "away"
                    k = int(np.argmin(np.abs(away)))
                    along[k] = -1.0 if toward[k] < 0 else 1.0
            goal = army + self.retreat_length * along / np.hypot(*along)
        return self.geometry.clamp(*np.clip(goal, lo, hi))

    def action_for(self, army_xy, goal_xy):
        if goal_xy is None:
            return self.n // 2
        x0, y0, x1, y1 = self._area()
        c = min(self.cols - 1, max(0, math.floor((goal_xy[0] - x0) * self.cols / (x1 - x0))))
        r = min(self.rows - 1, max(0, math.floor((goal_xy[1] - y0) * self.rows / (y1 - y0))))
        return r * self.cols + c


class ScreenActions(GridActions):
    """Every playable pixel is one action (a grid of the playable pixel rectangle)."""

    def __init__(self, function: str = "Move_screen"):
        super().__init__(1, 1, function)

    def bind(self, geometry):
        super().bind(geometry)
        self.rows, self.cols = geometry.shape
        return self
