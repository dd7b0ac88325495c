"""What the façade (``MinigameEnv``) and the batched core (``BatchedMinigameEnv``) share: the parts
they compose, what the parts read of a world's feature screen (its *scene*), the infos built from
it, the turn of per-unit control and the end-of-episode rule.

Each env keeps only what differs between pysc2 calls and the core's arrays: selecting, issuing a
command and reading the screen. The façade/batched equality tests (``tests/minigame/``) play both
step for step and compare observations, rewards and infos.

A scene (one dict per world) holds ``army_xy`` (the own units' centre in continuous screen pixels;
per unit: the unit in turn's pixel centre; None: no own unit on screen), ``target_xy`` (the map's
target rule), ``enemy_xy`` (the enemies' centre, where the action space reads it), ``damage`` (the
player's damage dealt and taken, pysc2's ``score_by_vital``) and, with per-unit control or unit
commands, ``others_xy`` and ``unit_xy``.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.envs import observations as ob
from sc2hrl.envs.action_spaces import ActionSpace, CompassActions
from sc2hrl.envs.maps import default_target, geometry
from sc2hrl.envs.rewards import Reward, Sparse


def _xy(point) -> tuple[float, float] | None:
    return None if point is None else tuple(map(float, point))


def split_turn(own: np.ndarray, turn: int) -> tuple[np.ndarray | None, list]:
    """``(the unit in turn's pixel centre, the others')`` of the own units' pixel centres ``own``
    ((n, 2), in the order of their tags) at turn count ``turn``."""
    if not len(own):
        return None, []
    k = turn % len(own)
    return own[k], [_xy(u) for i, u in enumerate(own) if i != k]


def episode_end(last, had_army, has_army):
    """``(terminated, truncated)``: an episode that ends without the own units it had is lost
    (terminated: all units died); any other end is out of time (truncated). Scalars or arrays."""
    terminated = last & had_army & ~has_army if isinstance(last, np.ndarray) else \
        bool(last and had_army and not has_army)
    truncated = last & ~terminated if isinstance(last, np.ndarray) else bool(last and not terminated)
    return terminated, truncated


class MinigameParts:
    """The parts of a minigame env and the scenes they read. Subclasses call :meth:`_init_parts` and
    give :meth:`_spaces` (how their gymnasium spaces follow the parts)."""

    def _init_parts(self, screen_size: int, map_name: str | None, target: str | None, observation, action_space,
                    reward) -> None:
        target = getattr(target, "value", target) or default_target(map_name)
        if target not in ob.TARGETS:
            raise ValueError(f"env.target: unknown {target!r}, choose one of {sorted(ob.TARGETS)}")
        self.geometry = geometry(map_name, int(screen_size))
        self.target_rule = ob.TARGETS[target]
        self.set_observation(observation or ob.UnitLayer())
        self.set_action_space(action_space or CompassActions())
        self.set_reward(reward or Sparse())

    # -- parts ---------------------------------------------------------------------------
    def set_observation(self, part: ob.Observation) -> None:
        """Use this observation reduction."""
        self.observation = part.bind(self.geometry)
        self._spaces()

    def set_action_space(self, part: ActionSpace) -> None:
        """Use this action space (one ``Discrete(part.n)`` action per world)."""
        self.actions = part.bind(self.geometry)
        self._spaces()

    def set_reward(self, part: Reward) -> None:
        """Use this reward."""
        self.reward = part

    def _spaces(self) -> None:
        raise NotImplementedError

    @property
    def turns(self) -> bool:
        """Whether the scenes follow the unit in turn (per-unit control or unit commands)."""
        return self.actions.per_unit or self.actions.unit_commands

    # -- scenes --------------------------------------------------------------------------
    def read_scene(self, screen: np.ndarray, own=None, turn: int = 0, damage=None, army: bool = True,
                   target: bool = True) -> dict:
        """The scene of one world's feature ``screen`` (pysc2's layers, (C, S, S)); ``own``: the own
        units' pixel centres in the order of their tags (needed for :attr:`turns`), ``turn`` the world's
        turn count; ``army`` / ``target``: whether to locate them (the batched core skips what no part
        reads)."""
        unit, others = split_turn(own, turn) if self.turns else (None, None)
        position = unit if self.actions.per_unit else (ob.army_position(screen) if army else None)
        goal = self.target_rule(screen, position) if target else None
        enemy = ob.enemy_position(screen) if self.actions.needs_enemies else None
        scene = {"army_xy": _xy(position), "target_xy": _xy(goal), "damage": damage, "enemy_xy": _xy(enemy)}
        if others is not None:
            scene["others_xy"] = others
        if self.actions.unit_commands:
            scene["unit_xy"] = _xy(unit)
        return scene

    def scene_info(self, scene: dict) -> dict:
        """The info entries of a scene that both envs report."""
        a, t = scene["army_xy"], scene["target_xy"]
        info = {"army_xy": a, "target_xy": t, "enemy_xy": scene.get("enemy_xy"),
                "distance": float(np.hypot(a[0] - t[0], a[1] - t[1])) if a is not None and t is not None else None}
        if self.turns:  # the pixels of the own units whose turn it is not
            info["others_xy"] = scene.get("others_xy", [])
        if self.actions.unit_commands:  # the pixel of the unit in turn (army_xy stays the army's)
            info["unit_xy"] = scene.get("unit_xy")
        return info
