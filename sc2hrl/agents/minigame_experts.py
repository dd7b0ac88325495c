"""Scripted minigame experts for supervised episodes: ``expert(obs, info) -> action index``.

They choose a goal from ``info`` (written by :class:`~sc2hrl.envs.minigame.MinigameEnv`) and
act through the env's own action space (``info["action_space"].action_for(army, goal)``), so the
same expert drives the compass, grid and screen agents. ``info["target_xy"]`` is already the
map's goal (beacon centre, nearest shard, weakest roach; ``env.target``), so the three experts
differ in how they read it and in what they do without one.
"""

from __future__ import annotations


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
