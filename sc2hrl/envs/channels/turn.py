"""``turn`` and ``turn_distance``: the own unit whose turn it is, with ``action_space.per_unit=true``.

In per-unit mode every step commands one own unit, the units taking turns in the order of their tags
(``sc2hrl.envs.action_spaces.ActionSpace.per_unit``). These channels show the network whom its Q values
command: ``turn``, one 0/1 plane, the unit's cell as the env's observation part draws a unit there;
``turn_distance``, two planes, every cell's closeness to it and to the nearest other own unit (what "the
shard nearest to me that the other marine is not nearer to" needs, readable at every cell by a network
whose convolutions see only a few cells around each: FullyConv [5, 3] sees 7 x 7). A skill trained with
them computes the same planes from its step info (``unit_xy``, ``others_xy``).
"""

from __future__ import annotations

import numpy as np

from sc2hrl.envs.channels.base import Channel, draw_pixel

KINDS = ("mark", "distance")


class TurnMarks:
    """The observation-sized planes of the unit in turn, cached per observation cell.

    ``mark``: one 0/1 plane, the cell of the unit in turn. ``distance``: two planes, the closeness
    ``R - d`` (clipped at 0; ``d`` in observation cells, ``R`` = ``reach``, by default the larger side)
    of every cell to the unit in turn and to the nearest other own unit. A reach under the grid's
    diagonal leaves the far corners at 0, where no cell is nearer than another.
    """

    def __init__(self, base, kind: str = "mark", reach: int | None = None):
        if kind not in KINDS:
            raise ValueError(f"turn channel: unknown kind {kind!r}, choose one of {list(KINDS)}")
        if reach is not None and not 1 <= int(reach) <= 255:
            raise ValueError(f"env.channels: turn_distance's reach must be in [1, 255] cells (uint8), got {reach}")
        self.base, self.kind, self.reach = base, kind, None if reach is None else int(reach)
        self.n = 1 if kind == "mark" else 2
        self._cells: dict[tuple[int, int], tuple[int, int]] = {}
        self._fields: dict[tuple[int, int], np.ndarray] = {}

    @property
    def shape(self) -> tuple[int, int]:
        part = self.base.observation
        return part.height, part.width

    @property
    def high(self) -> int:
        return 1 if self.kind == "mark" else (self.reach or max(self.shape))

    def cell(self, xy) -> tuple[int, int]:
        """The observation cell (row, col) a unit at screen pixel ``xy`` is drawn in."""
        part = self.base.observation
        size = part.geometry.size
        pixel = (min(size - 1, max(0, int(xy[0]))), min(size - 1, max(0, int(xy[1]))))
        if pixel not in self._cells:
            mark = draw_pixel(part, pixel)
            r, c = np.unravel_index(int(np.argmax(mark)), mark.shape) if mark.any() else (-1, -1)
            self._cells[pixel] = (int(r), int(c))
        return self._cells[pixel]

    def _field(self, cell) -> np.ndarray:
        if cell not in self._fields:
            if self.kind == "mark":
                field = np.zeros(self.shape, np.uint8)
                if cell[0] >= 0:
                    field[cell] = 1
            else:
                rows, cols = np.indices(self.shape)
                d = np.hypot(rows - cell[0], cols - cell[1])
                field = np.clip(np.rint(self.high - d), 0, self.high).astype(np.uint8)
            self._fields[cell] = field
        return self._fields[cell]

    def __call__(self, xy, others=()) -> np.ndarray:
        """(n, H, W) uint8: the planes of the unit in turn at ``xy`` (None: no unit, zeros)."""
        out = np.zeros((self.n, *self.shape), np.uint8)
        if xy is None:
            return out
        out[0] = self._field(self.cell(xy))
        if self.kind == "distance":
            for other in others:
                np.maximum(out[1], self._field(self.cell(other)), out=out[1])
        return out


class TurnChannel(Channel):
    """``turn``: the unit in turn's cell (``turn_distance``: :class:`TurnDistanceChannel`)."""

    kind = "mark"

    def __init__(self, base, num_worlds: int, reach: int | None = None):
        super().__init__(base, num_worlds)
        if not getattr(base.actions, "per_unit", False):
            raise ValueError("env.channels: the turn channels mark the unit in turn of action_space.per_unit=true")
        self.marks = TurnMarks(base, self.kind, reach)
        self.n, self.high = self.marks.n, self.marks.high

    def draw(self, w, info):
        scene = self.base.scene(w)
        return self.marks(scene["army_xy"], scene.get("others_xy", ()))


class TurnDistanceChannel(TurnChannel):
    """``turn_distance``: every cell's closeness to the unit in turn and to the nearest other own unit
    (``reach``: the cells over which it falls to 0; null: the observation's larger side)."""

    kind = "distance"
