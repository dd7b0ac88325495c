"""Scripted minigame experts for supervised episodes: ``expert(obs, info) -> action index``.

They choose a goal from ``info`` (written by :class:`~sc2hrl.envs.minigame.MinigameEnv`) and
act through the env's own action space (``info["action_space"].action_for(army, goal)``), so the
same expert drives the compass, grid and screen agents. ``info["target_xy"]`` is already the
map's goal (beacon centre, nearest shard, weakest roach; ``env.target``), so the three experts
differ in how they read it and in what they do without one.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.engine.units import ENEMY, SELF
from sc2hrl.envs.channels import weapon as wc


class _MinigameExpert:
    """Move the army towards ``info["target_xy"]``; without a goal, the action space's default."""

    def goal(self, info: dict):
        return info.get("target_xy")

    def __call__(self, obs, info: dict) -> int:
        actions = info["action_space"]
        return int(actions.action_for(info.get("army_xy"), self.goal(info)))


class MoveToBeaconExpert(_MinigameExpert):
    """Straight to the beacon's centre (``target: centroid_neutral``)."""


class NearestShardExpert(_MinigameExpert):
    """To the mineral shard nearest to the army's centre (``target: nearest_neutral``)."""


class FocusFireExpert(_MinigameExpert):
    """Attack the weakest roach (``target: weakest_enemy``; the action space's function should be
    ``Attack_screen``). With no roach on screen it keeps the army where it is."""

    def goal(self, info):
        return info.get("target_xy") or info.get("army_xy")


class NearestObjectiveExpert(_MinigameExpert):
    """ComplexDomain: to the nearest beacon, shard or roach (``target: nearest_other``); use
    ``Attack_screen`` so that the army fights on the way."""

    def goal(self, info):
        return info.get("target_xy") or info.get("army_xy")


class KiteExpert(_MinigameExpert):
    """Stutter-step on DefeatRoaches: ``benchmarks/dr_targeting.py``'s ``kite`` rule through a grid with
    ``retreat=true``, read from ``info["units"]`` (the ``weapon`` channel of ``env.channels``).

    While fewer than half of the marines have their weapon ready and a roach is within ``kite_near``
    world units (centre to centre) of a marine, the grid's retreat (Move_screen away from the roaches);
    otherwise Attack_screen on the roach killed soonest (``target="kill_time"``): the fewest hit points per
    marine within ``near`` of it (weapon range 5 plus the two radii); or on the roach with the fewest hit
    points (``target="weakest"``, :class:`FocusFireExpert`'s choice, which an observation's hit points
    channel shows). Without roaches or marines it keeps the army where it is, as FocusFireExpert."""

    TARGETS = ("kill_time", "weakest")

    def __init__(self, near: float = 5.9, kite_near: float = 5.5, target: str = "kill_time"):
        if target not in self.TARGETS:
            raise ValueError(f"KiteExpert: unknown target {target!r}, choose one of {list(self.TARGETS)}")
        self.near, self.kite_near, self.target = float(near), float(kite_near), target

    def __call__(self, obs, info: dict) -> int:
        retreat, attack = self.choices(info)
        return retreat if retreat is not None else attack

    def choices(self, info: dict) -> tuple[int | None, int]:
        """(the retreat's index where the rule steps back, else None; the Attack_screen index it clicks
        otherwise), apart, so that a benchmark can mix either with another policy's."""
        actions, units = info["action_space"], info.get("units")
        if units is None or getattr(actions, "retreat_index", None) is None:
            raise ValueError("KiteExpert needs action_space.retreat=true and env.channels with weapon "
                             "(it reads the weapons' cooldowns from info['units'])")
        own = units[units[:, wc.ALLIANCE] == SELF]
        enemy = units[units[:, wc.ALLIANCE] == ENEMY]
        if not len(own) or not len(enemy):
            return None, int(actions.action_for(info.get("army_xy"), info.get("army_xy")))
        per_unit = actions.geometry.size / actions.geometry.width  # pixels per world unit
        xy = [wc.X, wc.Y]
        d = np.linalg.norm(enemy[:, None, xy] - own[None, :, xy], axis=2) / per_unit
        back = np.mean(own[:, wc.COOLDOWN] <= 0) < 0.5 and d.min() < self.kite_near
        hp = enemy[:, wc.HEALTH]
        k = int(np.argmin(hp if self.target == "weakest" else hp / np.maximum((d <= self.near).sum(axis=1), 0.5)))
        attack = int(actions.action_for(None, (enemy[k, wc.X] + 0.5, enemy[k, wc.Y] + 0.5)))
        return (int(actions.retreat_index) if back else None), attack
