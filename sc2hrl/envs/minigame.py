"""``MinigameEnv``: a gymnasium env over any pysc2-style env (the embedded engine, the real game).

It composes three swappable parts: an observation reduction (``sc2hrl.envs.observations``), a
discrete action space (``sc2hrl.envs.action_spaces``) and a reward (``sc2hrl.envs.rewards``).
Only pysc2's interface is used (``reset()/step()`` returning tuples of ``TimeStep``s,
``FunctionCall`` actions), so pysc2's own ``SC2Env``, its ``mock_sc2_env.SC2TestEnv`` and
``sc2hrl.engine``'s ``EmbeddedSC2Env`` all work. What it shares with the batched core (the parts,
the scenes, the infos, the end rule) is ``sc2hrl.envs.scene``; here are the pysc2 calls that select,
command and read the screen. See docs/envs.md.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from pysc2.env.environment import StepType
from pysc2.lib import actions as sc_actions
from pysc2.lib.features import FeatureUnit as FU

from sc2hrl.engine.functions import NO_OP, SELECT_ARMY, SELECT_POINT
from sc2hrl.engine.units import SELF
from sc2hrl.envs import observations as ob
from sc2hrl.envs.action_spaces import ActionSpace
from sc2hrl.envs.maps import MINIGAMES, default_target
from sc2hrl.envs.rewards import Reward
from sc2hrl.envs.sc2_backend import BACKENDS, GameSource
from sc2hrl.envs.scene import MinigameParts, episode_end

PALETTE = np.array([[15, 15, 20], [80, 200, 80], [80, 80, 200], [230, 200, 60], [220, 60, 60]], np.uint8)
NEEDS_FEATURE_UNITS = ("{what} needs env.use_feature_units=true (the env reads the units' pixels, tags, "
                       "selection and cooldowns from pysc2's feature_units)")


def _call(function_id: int, *args):
    return sc_actions.FunctionCall(function_id, list(args))


class MinigameEnv(GameSource, MinigameParts, gym.Env):
    """A pysc2 minigame as a gymnasium env with a Discrete action space and uint8 screens.

    Args:
        sc2_env: a pysc2-style env, or a factory ``random_seed -> env`` (built lazily at the
            first reset; rebuilt with the new seed on ``reset(seed=...)`` if ``rebuild_on_seed``).
        screen_size: the feature screen's size S (checked against the env's spec).
        observation, action_space, reward: the parts (defaults: :class:`UnitLayer` 64 x 64,
            :class:`CompassActions`, :class:`Sparse`); ``set_*`` swaps them later.
        target: how ``info["target_xy"]`` is found (a key of ``observations.TARGETS``).
        select_step_mul: game loops spent on the ``select_army`` that precedes an action whose
            function is not available (the selection is part of the same agent step).
        info_screen: put a copy of the raw feature screen in every ``info["screen"]`` (the
            hierarchical agent's skills compute their own observations from it).
        map_name: the map (its screen geometry: its camera's start and playable region; None: the
            first minigames').

    ``info`` of every step: ``score`` (the game's reward this step), ``army_xy`` and
    ``target_xy`` (continuous screen pixels or None), ``distance`` (pixels, None when unknown),
    ``target_pixel`` (the pixel the action aimed at), ``selected_first`` (a selection was
    issued first), ``game_loop``, ``action_space`` (the part, for experts: ``action_for``) and, with
    ``info_screen``, ``screen`` (a copy of the raw ``(27, S, S)`` feature screen). With per-unit
    control (``action_space.per_unit``) ``army_xy`` is the pixel of the unit whose turn is next and
    ``others_xy`` those of the other own units; with unit commands ``unit_xy`` is that unit's.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, sc2_env: Any, screen_size: int = 64, observation: ob.Observation | None = None,
                 action_space: ActionSpace | None = None, reward: Reward | None = None,
                 target: str = "nearest_other", rebuild_on_seed: bool = True, select_step_mul: int = 1,
                 render_mode: str | None = None, info_screen: bool = False, map_name: str | None = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']}, got {render_mode!r}")
        if self._init_source(sc2_env, rebuild_on_seed):
            screen_size = int(sc2_env.observation_spec()[0]["feature_screen"][-1])
        self.select_step_mul = int(select_step_mul)
        self.info_screen = bool(info_screen)
        self.render_mode = render_mode
        self._init_parts(screen_size, map_name, target, observation, action_space, reward)
        self._timestep = None
        self._scene = {"army_xy": None, "target_xy": None}
        self._had_army = False
        self._turn = 0

    def _spaces(self) -> None:
        if hasattr(self, "observation"):
            self.observation_space = self.observation.space
        if hasattr(self, "actions"):
            self.action_space = gym.spaces.Discrete(self.actions.n)

    @property
    def sc2_env(self):
        """The wrapped pysc2-style env (None before the first reset of a lazily built one)."""
        return self._env

    # -- gymnasium API -------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if self._build_for(seed):
            spec_size = int(self._env.observation_spec()[0]["feature_screen"][-1])
            if spec_size != self.geometry.size:
                raise ValueError(f"env.screen_size is {self.geometry.size} but the env renders {spec_size}")
        self._timestep = self._env.reset()[0]
        self._turn = 0
        self._scene = self._read_scene(self._timestep)
        self._had_army = self._scene["army_xy"] is not None
        return self.observation(self._timestep.observation), self._info(0.0, None, False)

    def step(self, action):
        if self._timestep is None:
            raise RuntimeError("MinigameEnv.step() before reset()")
        before, score, selected = self._scene, 0.0, False
        target = self.actions.target(int(action), before["army_xy"], before.get("enemy_xy"),
                                     self.screen() if self.actions.needs_screen else None)
        function_id = self.actions.function_of(int(action))
        ts = self._timestep
        unit_mode = self.actions.unit_commands
        is_unit = self.actions.is_unit(int(action))
        if (self.actions.per_unit or is_unit) and target is not None:
            ts, score, selected = self._select_turn(ts)
        elif unit_mode and target is not None and self._partly_selected(ts):
            # the last command went to one unit: the whole army again (as after a cycle's reselection)
            ts, score, selected = self._select_army(ts)
        elif target is not None and function_id not in ts.observation["available_actions"]:
            if SELECT_ARMY in ts.observation["available_actions"]:
                ts, score, selected = self._select_army(ts)
        if ts.step_type != StepType.LAST:
            ok = target is not None and function_id in ts.observation["available_actions"]
            call = _call(function_id, [0], list(target)) if ok else _call(NO_OP)
            ts = self._env.step([call])[0]
            score += float(ts.reward)
        self._timestep = ts
        if is_unit or not unit_mode:  # with unit commands the turn passes on a command to the unit
            self._turn += 1
        self._scene = self._read_scene(ts)
        army = self._scene["army_xy"] is not None
        self._had_army |= army
        reward = self.reward(score, before, self._scene, self.geometry.diagonal)
        terminated, truncated = episode_end(ts.step_type == StepType.LAST, self._had_army, army)
        return self.observation(ts.observation), float(reward), terminated, truncated, \
            self._info(score, target, selected)

    def render(self):
        """An RGB frame: the engine's renderer when it has one, else the player_relative layer."""
        if self.render_mode != "rgb_array" or self._timestep is None:
            return None
        if hasattr(self._env, "render_rgb"):
            return self._env.render_rgb()
        pr = np.clip(np.asarray(self._timestep.observation["feature_screen"][ob.PLAYER_RELATIVE]), 0, 4)
        return np.repeat(np.repeat(PALETTE[pr], 4, axis=0), 4, axis=1)

    def observe(self, timestep) -> tuple[np.ndarray, dict]:
        """Adopt a pysc2 ``TimeStep`` played outside this env (pysc2's ``run_loop`` driving a
        :class:`~sc2hrl.loops.pysc2_agent.TrainedAgent`): its observation and step info."""
        self._timestep = timestep
        self._scene = self._read_scene(timestep)
        return self.observation(timestep.observation), self._info(float(timestep.reward or 0.0), None, False)

    # -- the per-world accessors the channels read (one world here: w = 0) ---------------
    def screen(self, w: int = 0) -> np.ndarray:
        """The feature screen of the latest observation (pysc2's layers, (C, S, S)): the one the next
        action is chosen on."""
        if self._timestep is None:
            raise RuntimeError("MinigameEnv.screen() before reset()")
        return np.asarray(self._timestep.observation["feature_screen"])

    def feature_units(self, w: int = 0) -> np.ndarray:
        """pysc2's ``feature_units`` of the latest observation (``env.use_feature_units=true``)."""
        units = None if self._timestep is None else self._timestep.observation.get("feature_units")
        if units is None:
            raise ValueError(NEEDS_FEATURE_UNITS.format(what="this env's channels"))
        return np.asarray(units)

    def scene(self, w: int = 0) -> dict:
        """The scene of the latest observation (``sc2hrl.envs.scene``)."""
        return self._scene

    # -- select, command, read ------------------------------------------------------------
    @staticmethod
    def _own_rows(ts) -> np.ndarray:
        """The ``feature_units`` rows of the own units, in the order of their tags."""
        units = ts.observation.get("feature_units")
        if units is None:
            raise ValueError(NEEDS_FEATURE_UNITS.format(what="action_space.per_unit=true and unit_commands=true"))
        units = np.asarray(units).reshape(-1, len(FU))
        own = units[units[:, FU.alliance] == SELF]
        return own[np.argsort(own[:, FU.tag], kind="stable")]

    def _own_units(self, ts) -> np.ndarray:
        """(n, 2) int pixels ``(x, y)`` of the own units in ``feature_units``, in the order of their tags."""
        return self._own_rows(ts)[:, [FU.x, FU.y]]

    def _partly_selected(self, ts) -> bool:
        """Whether an own unit is not selected (``feature_units``' ``is_selected``): after a command to
        one unit, a command to the army selects it whole first."""
        own = self._own_rows(ts)
        return bool(len(own)) and not own[:, FU.is_selected].all()

    def _select_army(self, ts):
        """pysc2's ``select_army`` (``select_step_mul`` game loops)."""
        ts = self._env.step([_call(SELECT_ARMY, [0])], step_mul=self.select_step_mul)[0]
        return ts, float(ts.reward), True

    def _select_turn(self, ts):
        """Select the unit in turn alone (pysc2's ``select_point``, ``select_step_mul`` game loops,
        every turn, so that a step lasts the same on every map and in the batched core)."""
        own = self._own_units(ts)
        if not len(own) or ts.step_type == StepType.LAST:
            return ts, 0.0, False
        unit = own[self._turn % len(own)]
        ts = self._env.step([_call(SELECT_POINT, [0], [int(unit[0]), int(unit[1])])],
                            step_mul=self.select_step_mul)[0]
        return ts, float(ts.reward), True

    def _read_scene(self, ts) -> dict:
        vital = ts.observation.get("score_by_vital")  # (dealt, taken, healed) x (life, shields, energy)
        damage = None if vital is None else (float(vital[0][0]), float(vital[1][0]))
        own = self._own_units(ts) + 0.5 if self.turns else None  # pixel centres
        return self.read_scene(np.asarray(ts.observation["feature_screen"]), own, self._turn, damage)

    def _info(self, score: float, target_pixel, selected: bool) -> dict:
        info = {"score": float(score), **self.scene_info(self._scene), "target_pixel": target_pixel,
                "selected_first": selected,
                "game_loop": int(np.asarray(self._timestep.observation["game_loop"]).reshape(-1)[0]),
                "action_space": self.actions}
        if self.info_screen:  # a copy: pysc2 envs may reuse their observation arrays
            info["screen"] = np.array(self._timestep.observation["feature_screen"])
        return info


def make_minigame(map_name: str, backend: str = "embedded", screen_size: int = 64, minimap_size: int = 64,
                  step_mul: int = 8, game_steps_per_episode: int | None = None, use_feature_units: bool = False,
                  sc2_env_class: str | None = None, observation: ob.Observation | None = None,
                  action_space: ActionSpace | None = None, reward: Reward | None = None,
                  target: str | None = None, select_step_mul: int = 1,
                  render_mode: str | None = None, info_screen: bool = False) -> MinigameEnv:
    """A :class:`MinigameEnv` on ``backend`` (``embedded`` or ``sc2``); the env config's ``_target_``.

    ``target`` defaults to the map's own (``sc2hrl.envs.maps``); ``sc2_env_class`` replaces pysc2's
    ``SC2Env`` on the sc2 backend (``pysc2.env.mock_sc2_env.SC2TestEnv`` for tests). The real game
    is launched once and not relaunched per seed.
    """
    backend, target = getattr(backend, "value", backend), getattr(target, "value", target)  # config enums
    if backend not in BACKENDS:
        raise ValueError(f"env.backend: unknown {backend!r}, choose one of {sorted(BACKENDS)}")
    settings = dict(map_name=map_name, screen_size=screen_size, minimap_size=minimap_size, step_mul=step_mul,
                    game_steps_per_episode=game_steps_per_episode, use_feature_units=use_feature_units)
    if backend == "sc2":
        settings["env_class"] = sc2_env_class
    elif sc2_env_class is not None:
        raise ValueError("env.sc2_env_class is used only with env.backend=sc2")
    factory = BACKENDS[backend](**settings)
    return MinigameEnv(factory, screen_size, observation=observation, action_space=action_space, reward=reward,
                       target=target or default_target(map_name),
                       rebuild_on_seed=backend == "embedded", select_step_mul=select_step_mul,
                       info_screen=info_screen, render_mode=render_mode, map_name=map_name)


def register_minigames() -> None:
    """Register ``sc2hrl/<Map>-v0`` (compass actions, sparse reward, embedded engine); idempotent."""
    for map_name, game in MINIGAMES.items():
        if game.env_id not in gym.registry:
            gym.register(id=game.env_id, entry_point="sc2hrl.envs.minigame:make_minigame",
                         kwargs={"map_name": map_name})


register_minigames()
