"""The allowed actions as a function of the observation: ``action_space.mask_own_cell`` and
``mask_off_objective``.

A grid agent that commands the whole army stands still when its greedy action is the cell the army
already stands in: the next screen is the same, so is the argmax, and the army idles for the rest
of the episode (the report's fault state; ``sc2hrl.loops.fault_states`` counts it as ``stuck``). On
CollectMineralShards a shard in such a cell is already picked up, so those actions are never worth
taking. A mask forbids them as a function of the observation alone, so acting and the TD target's
max read the same mask from the replay's observations (``DQNPolicy.action_mask``), and a skill
trained with it applies it wherever it acts (``sc2hrl.agents.skills.PolicySkill``).

- :class:`ArmyCellMask`: the army commanded as one: no cell of its own units (``own``), only cells of
  the objective (``objective``), read from the observation part's channels.
- :class:`OwnCellMask`: per-unit control: no command of the unit in turn to its own cell, read from
  its turn channel.
"""

from __future__ import annotations

import numpy as np
import torch

from sc2hrl.envs.channels import TurnMarks, draw_pixel


def cell_actions(part, actions) -> np.ndarray:
    """bool (H * W, n_actions): per cell of observation ``part`` (row-major), the actions whose
    cells hold one of its playable pixels. The observation's cells and the action grid's do not
    share every edge (the playable pixels are pooled into the one, the continuous area is cut into
    the other), so a cell overlaps one, two or four action cells."""
    h, w = part.height, part.width
    blocked = np.zeros((h * w, int(actions.n)), bool)
    x_min, y_min, x_max, y_max = part.geometry.pixel_box
    for x in range(x_min, x_max + 1):
        for y in range(y_min, y_max + 1):
            mark = draw_pixel(part, (x, y))
            if mark.any():
                r, c = np.unravel_index(int(np.argmax(mark)), mark.shape)
                blocked[r * w + c, actions.action_for(None, (x + 0.5, y + 0.5))] = True
    return blocked


def _check_cells(actions, key: str) -> None:
    if not hasattr(actions, "action_for") or getattr(actions, "needs_army", True):
        raise ValueError(f"action_space.{key} applies to grid and screen actions (a cell per "
                         f"action), not {type(actions).__name__}")


class ArmyCellMask:
    """``obs (B, C, H, W) -> bool (B, n_actions)``: the actions allowed where the army is commanded as
    one. ``own``: every action but those onto a cell of channel ``part.own_channel`` that holds an own
    unit (a row with none allowed allows all). ``objective``: only the actions onto a cell of channel
    ``part.objective_channel`` that holds the objective (a shard, a roach: no click on empty ground;
    a row without a visible objective allows all). Actions without a cell, the grid's no-op and
    retreat, are always allowed.

    Args:
        part: the observation part (bound to its screen), one with the channels the modes read
            (``own_channel``: ``ObjectiveChannels``, ``ObjectiveMap``, ``UnitChannels``;
            ``objective_channel``: ``ObjectiveChannels``).
        actions: a grid or screen action space (a fixed pixel per action).
        own, objective: the two rules, either or both.
    """

    def __init__(self, part, actions, own: bool = True, objective: bool = False):
        if not (own or objective):
            raise ValueError("ArmyCellMask: own, objective or both")
        if own and part.own_channel is None:
            raise ValueError(f"action_space.mask_own_cell needs an observation with an own-unit channel "
                             f"(ObjectiveChannels, ObjectiveMap, UnitChannels), not {type(part).__name__}")
        if objective and part.objective_channel is None:
            raise ValueError(f"action_space.mask_off_objective needs an observation with an objective-unit "
                             f"channel (ObjectiveChannels), not {type(part).__name__}")
        _check_cells(actions, "mask_own_cell" if own else "mask_off_objective")
        self.own = int(part.own_channel) if own else None
        self.objective = int(part.objective_channel) if objective else None
        cells = cell_actions(part, actions)
        self.blocked = torch.as_tensor(cells, dtype=torch.float32)
        self.cell_less = torch.as_tensor(~cells.any(axis=0))  # the no-op, the retreat

    def __call__(self, obs: torch.Tensor) -> torch.Tensor:
        if self.blocked.device != obs.device:
            self.blocked, self.cell_less = self.blocked.to(obs.device), self.cell_less.to(obs.device)
        allowed = torch.ones(len(obs), self.blocked.shape[1], dtype=torch.bool, device=obs.device)
        if self.objective is not None:
            there = (obs[:, self.objective].flatten(1) > 0).to(self.blocked.dtype)
            onto = ((there @ self.blocked) > 0) | self.cell_less
            allowed = onto | ~there.any(dim=1, keepdim=True)
        if self.own is not None:
            own = (obs[:, self.own].flatten(1) > 0).to(self.blocked.dtype)
            kept = allowed & ((own @ self.blocked) == 0)
            allowed = torch.where(kept.any(dim=1, keepdim=True), kept, allowed)
        return allowed


class OwnCellMask:
    """``action_space.mask_own_cell=true`` in per-unit mode: the actions that send the unit in turn to
    its own cell are not allowed, read from its turn channel (observation index ``channel``).

    A per-unit grid agent whose greedy argmax falls on the unit's own cell commands it to stand where it
    stands, and the next turns see the same screen: the report's fault state, the marines idle for the
    rest of the episode (benchmarks/results/minigame_learning/notes.md). Called on a float batch
    ``(B, C, H, W)`` of observations it returns the allowed actions, bool ``(B, n_actions)``; a row without
    a unit in turn allows every action. The observation's cells and the action grid's do not share every
    edge, so the actions blocked for a unit are those of every action cell its observation cell overlaps:
    one, or two or four where an edge is shifted (CollectMineralShards' 20 x 20 grids: 144, 192 and 64 of
    the 400 cells).
    """

    def __init__(self, marks: TurnMarks, actions, channel: int):
        _check_cells(actions, "mask_own_cell")
        self.channel = int(channel)  # the plane of the unit in turn: the first turn plane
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


def view_mask(view, base):
    """The mask of ``base.actions``' ``mask_own_cell`` / ``mask_off_objective`` for the observations of
    ``view`` (an :class:`~sc2hrl.envs.channels.AgentView` over ``base``), or None."""
    actions = base.actions
    own, objective = bool(getattr(actions, "mask_own_cell", False)), bool(getattr(actions, "mask_off_objective", False))
    if not (own or objective):
        return None
    if getattr(actions, "per_unit", False):
        if objective:
            raise ValueError("action_space.mask_off_objective masks the army's clicks; with per_unit=true: not supported")
        turn = [c for c in view.channels if isinstance(getattr(c, "marks", None), TurnMarks)]
        if not turn:
            raise ValueError("action_space.mask_own_cell with per_unit=true reads the unit in turn from its channel: "
                             "add env.channels=[turn] (or turn_distance)")
        return OwnCellMask(turn[0].marks, actions, view.channel_index(turn[0]))
    return ArmyCellMask(base.observation, actions, own, objective)
