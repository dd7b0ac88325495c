"""``action_space.per_unit=true``: the own units take turns, one command each, marked on the screen.

A grid agent that moves the whole army to one cell sends both CollectMineralShards marines to the
same shard: the scripted experts that beat it command each marine alone (pysc2's
``CollectMineralShardsFeatureUnits``: select one marine, move it, select the other). In per-unit
mode every step selects the own unit whose turn it is (pysc2's ``select_point``, ``select_step_mul``
game loops, the same on the façade and in the batched core) and sends the action's command to it
alone; the units take turns in the order of their tags. The observation gains the channels of the unit
whose turn is next (``action_space.turn_channels``: ``mark``, one 0/1 channel, its cell as the env's
observation part draws a unit there; ``distance``, two channels, every cell's closeness to it and to
the nearest other own unit), so the network knows whom its Q values command. ``info["army_xy"]`` is that
unit's pixel centre, so the scripted experts steer it (NearestShardExpert: to the shard nearest to it).

On the façade and the real game the units' pixels and tags come from ``feature_units``
(``env.use_feature_units=true``); the batched core reads its own unit arrays.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch

from sc2hrl.envs.army_cells import cell_actions
from sc2hrl.envs.order_channel import StackedChannels, VectorStackedChannels, draw_pixel, with_channels

CHANNELS = ("mark", "distance")


class TurnMarks:
    """The observation-sized channels of the unit in turn, cached per observation cell.

    ``mark``: one 0/1 channel, the cell of the unit in turn. ``distance``: two channels, the
    closeness ``R - d`` (clipped at 0; ``d`` in observation cells, ``R`` = ``reach``, by default the
    larger side) of every cell to the unit in turn and to the nearest other own unit: what "the shard
    nearest to me that the other marine is not nearer to" needs, readable at every cell by a network
    whose convolutions see only a few cells around each (FullyConv [5, 3]: 7 x 7). A reach under the
    grid's diagonal leaves the far corners at 0, where no cell is nearer than another.
    """

    def __init__(self, base, channels: str = "mark", reach: int | None = None):
        if channels not in CHANNELS:
            raise ValueError(f"action_space.turn_channels: unknown {channels!r}, choose one of {list(CHANNELS)}")
        if reach is not None and not 1 <= int(reach) <= 255:
            raise ValueError(f"action_space.turn_reach must be in [1, 255] cells (uint8), got {reach}")
        self.base, self.kind, self.reach = base, channels, None if reach is None else int(reach)
        self.n = 1 if channels == "mark" else 2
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
        """(n, H, W) uint8: the channels of the unit in turn at ``xy`` (None: no unit, zeros)."""
        out = np.zeros((self.n, *self.shape), np.uint8)
        if xy is None:
            return out
        out[0] = self._field(self.cell(xy))
        if self.kind == "distance":
            for other in others:
                np.maximum(out[1], self._field(self.cell(other)), out=out[1])
        return out


class OwnCellMask:
    """``action_space.mask_own_cell=true``: the actions that send the unit in turn to its own cell are
    not allowed, a function of the observation alone (its turn channel), so acting and the TD target's
    max read the same mask from the replay's observations with nothing stored beside them.

    A per-unit grid agent whose greedy argmax falls on the unit's own cell commands it to stand where it
    stands, and the next turns see the same screen: the report's fault state, the marines idle for the
    rest of the episode (docs/minigames.md). Called on a float batch ``(B, C, H, W)`` of observations
    whose last channels are the turn channels, it returns the allowed actions, bool ``(B, n_actions)``;
    a row without a unit in turn allows every action. The observation's cells and the action grid's do
    not share every edge (the screen's playable pixels are pooled into the one and the continuous area
    is cut into the other), so the actions blocked for a unit are those of every action cell its
    observation cell overlaps: one, or two or four where an edge is shifted (CollectMineralShards'
    20 x 20 grids: 144, 192 and 64 of the 400 cells).
    """

    def __init__(self, marks: TurnMarks, actions):
        if not hasattr(actions, "action_for") or getattr(actions, "needs_army", True):
            raise ValueError(f"action_space.mask_own_cell applies to grid and screen actions (a cell per "
                             f"action), not {type(actions).__name__}")
        self.channel = -marks.n  # the channel of the unit in turn: the first turn channel
        self.high = float(marks.high)  # its value at the unit's cell (mark 1, distance the reach)
        blocked = cell_actions(marks.base.observation, actions)
        # one more row, allowing everything: observations without a unit in turn
        self.allowed = torch.as_tensor(np.vstack([~blocked, np.ones((1, blocked.shape[1]), bool)]))

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        turn = obs[:, self.channel].flatten(1)
        value, cell = turn.max(dim=1)
        if self.allowed.device != obs.device:
            self.allowed = self.allowed.to(obs.device)
        return self.allowed[torch.where(value >= self.high - 0.5, cell, len(self.allowed) - 1)]


class TurnChannel(StackedChannels):
    """One MinigameEnv in per-unit mode whose observations end with the channels of the unit in turn."""

    def __init__(self, env: gym.Env, channels: str = "mark", reach: int | None = None, mask_own_cell: bool = False):
        super().__init__(env)
        base = env.unwrapped
        base.set_per_unit(True)
        self.marks = TurnMarks(base, channels, reach)
        self.observation_space = with_channels(env.observation_space, self.marks.n, self.marks.high)
        self.action_mask = OwnCellMask(self.marks, base.actions) if mask_own_cell else None

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        return np.concatenate([obs, self.marks(info["army_xy"], info.get("others_xy", ()))], axis=0)


class VectorTurnChannel(VectorStackedChannels):
    """The same for the batched engine core: every world's unit in turn, its channels per world."""

    def __init__(self, envs: gym.vector.VectorEnv, channels: str = "mark", reach: int | None = None,
                 mask_own_cell: bool = False):
        super().__init__(envs)
        base = envs.unwrapped
        if not hasattr(base, "set_per_unit"):
            raise ValueError(f"action_space.per_unit=true needs minigame envs (env.batched=true or one "
                             f"env), not {type(base).__name__}")
        base.set_per_unit(True)
        self.marks = TurnMarks(base, channels, reach)
        self.single_observation_space = with_channels(envs.single_observation_space, self.marks.n, self.marks.high)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self.action_mask = OwnCellMask(self.marks, base.actions) if mask_own_cell else None

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        base = self.env.unwrapped
        turn = [self.marks(xy, others) for xy, others in zip(base.army_pixels(), base.other_pixels())]
        return np.concatenate([obs, np.stack(turn)], axis=1)


def add_per_unit(env, channels: str = "mark", reach: int | None = None, mask_own_cell: bool = False):
    """Put the MinigameEnv (or the batched core) under ``env`` in per-unit mode, with its turn channels
    (``mask_own_cell``: and the wrapper's ``action_mask``, an :class:`OwnCellMask`)."""
    if isinstance(env, gym.vector.VectorEnv):
        return VectorTurnChannel(env, channels, reach, mask_own_cell)
    if not hasattr(env.unwrapped, "set_per_unit"):
        raise ValueError(f"action_space.per_unit=true needs a minigame env (env=collect_mineral_shards, ...), "
                         f"not {type(env.unwrapped).__name__}")
    return TurnChannel(env, channels, reach, mask_own_cell)
