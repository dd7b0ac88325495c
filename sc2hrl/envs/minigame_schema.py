"""Structured-config schema of the minigame env options (``conf/env/move2beacon.yaml`` ...).

``register_minigame_configs(cs)`` stores it as ``env/base_minigame``; each minigame env option
lists ``base_minigame`` first in its defaults, so a misspelt key or a wrong type fails at
composition. Every field but ``expert``, ``num_envs``, ``vector`` and ``batched`` goes to
:func:`sc2hrl.envs.minigame.make_minigame`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from omegaconf import MISSING


class Backend(str, Enum):
    embedded = "embedded"  # sc2hrl.engine (no game binary)
    sc2 = "sc2"  # pysc2's real SC2Env (StarCraft II + mini_games maps under $SC2PATH)


class Target(str, Enum):
    centroid_neutral = "centroid_neutral"  # the beacon's centre
    nearest_neutral = "nearest_neutral"  # the nearest mineral shard
    unclaimed_neutral = "unclaimed_neutral"  # the nearest shard no other own unit is nearer to (per unit)
    weakest_enemy = "weakest_enemy"  # the roach with the fewest hit points
    nearest_other = "nearest_other"  # the nearest neutral or enemy pixel


def _unit_layer() -> dict:
    return {"_target_": "sc2hrl.envs.observations.UnitLayer", "height": 64, "width": 64}


@dataclass
class MinigameEnvConfig:
    """A pysc2 minigame as a gymnasium env (:class:`~sc2hrl.envs.minigame.MinigameEnv`)."""

    _target_: str = "sc2hrl.envs.minigame.make_minigame"
    map_name: str = MISSING  # a SC2LE minigame (MoveToBeacon, ..., BuildMarines) or ComplexDomain (embedded only)
    backend: Backend = Backend.embedded  # embedded engine or the real game
    screen_size: int = 64  # feature screen S x S
    minimap_size: int = 64  # feature minimap
    step_mul: int = 8  # game loops per agent step
    game_steps_per_episode: int | None = None  # episode limit in game loops; null: the map's own
    use_feature_units: bool = False  # request pysc2 feature_units (not needed by the wrapper)
    sc2_env_class: str | None = None  # replaces pysc2's SC2Env on backend=sc2 (tests: mock_sc2_env.SC2TestEnv)
    observation: Any = field(default_factory=_unit_layer)  # _target_ node: UnitLayer or UnitChannels
    target: Target | None = None  # what info["target_xy"] is; null: the map's own
    select_step_mul: int = 1  # game loops of the select_army issued before an unavailable action
    info_screen: bool = False  # a copy of the raw feature screen in info["screen"] (agent=hdrln's skills need it)
    # what the agent sees after the observation part, in order: names or {name: ..., option: ...} of
    # sc2hrl.envs.channels.CHANNELS (order, target, weapon, turn, turn_distance)
    channels: list[Any] = field(default_factory=list)
    expert: Any = None  # _target_ node of a scripted expert (sc2hrl.agents.minigame_experts)
    num_envs: int = 1  # worlds stepped together by the training loop
    # sync: the façades in this process; async: one subprocess each (gymnasium's AsyncVectorEnv), what the
    # real game needs (env.backend=sc2: one game per process, each at a few hundred steps/s)
    vector: str = "sync"
    batched: bool = False  # num_envs worlds in one batched engine core instead of num_envs facades (embedded)


def register_minigame_configs(cs) -> None:
    """Store the minigame env schema as ``env/base_minigame`` in the ConfigStore ``cs``."""
    cs.store(group="env", name="base_minigame", node=MinigameEnvConfig)
