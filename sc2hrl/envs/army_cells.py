"""``action_space.mask_own_cell=true`` without per-unit control: the army may not be sent to a cell
that holds one of its own units.

A grid agent that commands the whole army stands still when its greedy action is the cell the army
already stands in: the next screen is the same, so is the argmax, and the army idles for the rest
of the episode (the report's fault state; ``sc2hrl.loops.fault_states`` counts it as ``stuck``). On
CollectMineralShards a shard in such a cell is already picked up, so those actions are never worth
taking. :class:`ArmyCellMask` forbids them as a function of the observation alone (its own-unit
channel), so acting and the TD target's max read the same mask from the replay's observations
(``DQNPolicy.action_mask``), and a skill trained with it applies it wherever it acts
(``sc2hrl.agents.skills.PolicySkill``). In per-unit mode the same key masks the cell of the unit in
turn instead (``sc2hrl.envs.per_unit.OwnCellMask``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch

from sc2hrl.envs.order_channel import draw_pixel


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
        if not hasattr(actions, "action_for") or getattr(actions, "needs_army", True):
            key = "mask_own_cell" if own else "mask_off_objective"
            raise ValueError(f"action_space.{key} applies to grid and screen actions (a cell per "
                             f"action), not {type(actions).__name__}")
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


class ArmyCellMasked(gym.Wrapper):
    """One minigame env whose ``action_mask`` is an :class:`ArmyCellMask` (observations unchanged)."""

    def __init__(self, env: gym.Env, own: bool = True, objective: bool = False):
        super().__init__(env)
        base = env.unwrapped
        self.action_mask = ArmyCellMask(base.observation, base.actions, own, objective)


class VectorArmyCellMasked(gym.vector.VectorWrapper):
    """The same for the batched engine core."""

    def __init__(self, envs: gym.vector.VectorEnv, own: bool = True, objective: bool = False):
        super().__init__(envs)
        base = envs.unwrapped
        self.action_mask = ArmyCellMask(base.observation, base.actions, own, objective)


def add_army_cell_mask(env, own: bool = True, objective: bool = False):
    """``env`` with an ``action_mask`` that keeps the army off its own cells (``own``) and on the
    objective's (``objective``)."""
    if isinstance(env, gym.vector.VectorEnv):
        return VectorArmyCellMasked(env, own, objective)
    if not hasattr(env.unwrapped, "observation") or not hasattr(env.unwrapped, "actions"):
        key = "mask_own_cell" if own else "mask_off_objective"
        raise ValueError(f"action_space.{key}=true needs a minigame env, not {type(env.unwrapped).__name__}")
    return ArmyCellMasked(env, own, objective)
