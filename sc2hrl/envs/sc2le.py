"""pysc2's full action space and SC2LE's observation, as gymnasium envs (``action_space=pysc2``).

The agent a researcher brings to a new map (Vinyals et al. 2017, section 4): it sees the feature
layers and the non-spatial features and chooses a pysc2 ``FunctionCall``: a function identifier
among those ``available_actions`` allows, and one value per argument type (a pixel of the screen or
the minimap, ``queued``, ``select_add``, the control group, ...). No expert, no map-specific channel.

**The action.** An int vector of :attr:`Interface.nvec`: the index of the function in pysc2's list
(573 functions), then one entry per pysc2 argument type (``actions.TYPES``, 13): spatial ones as the
flat pixel index ``y * S + x``. :meth:`Interface.call` turns it into the call, taking the entries
of the argument types the function has; the others are ignored (the policy's log-probability counts
only the used ones: ``sc2hrl.learning.calls``). A function that is not available (the policy masks
them, so only an outside caller can send one) becomes a no-op.

**The observation.** One float32 array ``(C, S, S)`` (S the screen size), so every loop, replay and
rollout of the project carries it unchanged:

- the screen features of ``screen_features``: categorical layers one-hot (``player_relative``: its 4
  non-empty values; ``unit_type``: one channel per unit kind of the minigames and one for any other;
  ``visibility_map``: explored, visible), scalars scaled to about [0, 1] (hit points ratio / 255,
  ``log1p`` of the density), binary ones as they are;
- the minimap features of ``minimap_features``, the same way, resampled to S x S (nearest pixel)
  where the minimap has another size;
- one plane whose first 11 pixels hold ``log1p`` of pysc2's ``player`` vector (non-spatial input);
- ``ceil(573 / S^2)`` planes whose first 573 pixels are 1 where the function is available.

:class:`Interface` knows the layout (``sc2hrl.networks.sc2le`` reads it apart). :class:`SC2LEEnv`
plays one pysc2-style env (the embedded façade or the real game); :class:`BatchedSC2LEEnv` many
worlds of the embedded engine's batched core, with the engine's own pysc2 call handling, the same
observation and the same calls.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from pysc2.env.environment import StepType
from pysc2.lib import actions as sc_actions
from pysc2.lib import features

from sc2hrl.engine import actions as engine_actions
from sc2hrl.engine import observation as engine_observation
from sc2hrl.engine import units
from sc2hrl.engine.render_features import unit_layers_batch
from sc2hrl.envs.sc2_backend import GameSource

FUNCTIONS = sc_actions.FUNCTIONS
TYPES = sc_actions.TYPES
SPATIAL = ("screen", "minimap", "screen2")
SCREEN_NAMES = features.ScreenFeatures._fields
MINIMAP_NAMES = features.MinimapFeatures._fields
N_PLAYER = len(features.Player)
NO_OP = int(FUNCTIONS.no_op.id)

SCREEN_DEFAULT = ("player_relative", "unit_type", "selected", "unit_hit_points_ratio", "unit_density",
                  "visibility_map", "build_progress", "buildable")
MINIMAP_DEFAULT = ("player_relative", "selected", "visibility_map", "camera")

# unit_type: one channel per unit kind of the engine; the real game's variants of a mineral field or a
# vespene geyser share its channel; any other unit type has the last channel
_MINERALS = (341, 483, 146, 147, 884, 885, 665, 666, 796, 797, 1961)
_GEYSERS = (342, 343, 344, 880, 881, 608)
N_UNIT_TYPES = len(units.UNITS) + 1
_UNIT_LUT = np.full(4096, N_UNIT_TYPES, dtype=np.int64)  # game type id -> channel + 1 (0: no unit)
_UNIT_LUT[0] = 0
for _k, _t in enumerate(units.GAME_TYPE):
    _UNIT_LUT[int(_t)] = _k + 1
_UNIT_LUT[list(_MINERALS)] = units.MINERAL_FIELD + 1
_UNIT_LUT[list(_GEYSERS)] = units.VESPENE_GEYSER + 1


@dataclass(frozen=True)
class Feature:
    """How one feature layer becomes channels: ``categorical`` (one channel per value of ``values``),
    ``scalar`` (``transform``: ``ratio`` x / 255, ``log`` log1p(x) / log(256), ``percent`` x / 100) or
    ``binary`` (x > 0)."""

    name: str
    kind: str
    values: tuple[int, ...] = ()
    transform: str = ""

    @property
    def channels(self) -> int:
        if self.name == "unit_type":
            return N_UNIT_TYPES
        return len(self.values) if self.kind == "categorical" else 1


# the features an agent can choose (``action_space.screen_features`` / ``minimap_features``)
FEATURES = {
    "player_relative": Feature("player_relative", "categorical", (1, 2, 3, 4)),
    "unit_type": Feature("unit_type", "categorical"),
    "visibility_map": Feature("visibility_map", "categorical", (1, 2)),
    "selected": Feature("selected", "binary"),
    "camera": Feature("camera", "binary"),
    "buildable": Feature("buildable", "binary"),
    "pathable": Feature("pathable", "binary"),
    "creep": Feature("creep", "binary"),
    "unit_hit_points_ratio": Feature("unit_hit_points_ratio", "scalar", transform="ratio"),
    "unit_shields_ratio": Feature("unit_shields_ratio", "scalar", transform="ratio"),
    "unit_energy_ratio": Feature("unit_energy_ratio", "scalar", transform="ratio"),
    "height_map": Feature("height_map", "scalar", transform="ratio"),
    "unit_density": Feature("unit_density", "scalar", transform="log"),
    "unit_hit_points": Feature("unit_hit_points", "scalar", transform="log"),
    "build_progress": Feature("build_progress", "scalar", transform="percent"),
}


def _encode(layer: np.ndarray, feature: Feature, out: np.ndarray) -> None:
    """Write ``layer`` ((n, H, W) ints) as ``feature``'s channels into ``out`` ((n, c, H, W) float32)."""
    if feature.name == "unit_type":
        idx = _UNIT_LUT[np.clip(layer, 0, len(_UNIT_LUT) - 1)]
        for c in range(N_UNIT_TYPES):
            np.equal(idx, c + 1, out=out[:, c])
    elif feature.kind == "categorical":
        for c, v in enumerate(feature.values):
            np.equal(layer, v, out=out[:, c])
    elif feature.kind == "binary":
        np.greater(layer, 0, out=out[:, 0])
    elif feature.transform == "ratio":
        np.multiply(layer, 1.0 / 255.0, out=out[:, 0], casting="unsafe")
    elif feature.transform == "percent":
        np.multiply(layer, 0.01, out=out[:, 0], casting="unsafe")
    else:  # log
        out[:, 0] = np.log1p(np.maximum(layer, 0)) / math.log(256.0)


class Interface:
    """The observation layout and the action vector of ``action_space=pysc2`` (see the module docstring).

    Args:
        screen_size: S, the screen's size (the observation is S x S).
        screen_features, minimap_features: names of pysc2's feature layers (keys of :data:`FEATURES`).
    """

    def __init__(self, screen_size: int, screen_features: Sequence[str] = SCREEN_DEFAULT,
                 minimap_features: Sequence[str] = MINIMAP_DEFAULT):
        self.size = int(screen_size)
        for group, names, allowed in (("screen", screen_features, SCREEN_NAMES),
                                      ("minimap", minimap_features, MINIMAP_NAMES)):
            bad = [n for n in names if n not in FEATURES or n not in allowed]
            if bad:
                usable = sorted(n for n in FEATURES if n in allowed)
                raise ValueError(f"action_space.{group}_features: unknown {bad}; choose from {usable}")
        self.screen = [FEATURES[n] for n in screen_features]
        self.minimap = [FEATURES[n] for n in minimap_features]
        self.n_screen = sum(f.channels for f in self.screen)
        self.n_minimap = sum(f.channels for f in self.minimap)
        self.n_functions = len(FUNCTIONS)
        self.mask_planes = math.ceil(self.n_functions / self.size ** 2)
        self.player_plane = self.n_screen + self.n_minimap
        self.mask_plane = self.player_plane + 1
        self.channels = self.mask_plane + self.mask_planes
        s2 = self.size * self.size
        self.arg_names = tuple(t.name for t in TYPES)
        self.arg_sizes = tuple(s2 if t.name in SPATIAL else int(t.sizes[0]) for t in TYPES)
        self.nvec = (self.n_functions, *self.arg_sizes)
        self.uses = np.zeros((self.n_functions, len(TYPES)), dtype=bool)  # function -> its argument types
        for f in FUNCTIONS:
            for a in f.args:
                self.uses[int(f.id), int(a.id)] = True

    @property
    def shape(self) -> tuple[int, int, int]:
        return self.channels, self.size, self.size

    # -- observation ----------------------------------------------------------------------
    def encode(self, screen: np.ndarray, minimap: np.ndarray, player: np.ndarray, available: Sequence,
               out: np.ndarray | None = None) -> np.ndarray:
        """The observations of n worlds: ``screen`` (n, 27, S, S) and ``minimap`` (n, 11, M, M) in pysc2's
        layer order, ``player`` (n, 11), ``available`` n lists of available function ids."""
        n, s = len(screen), self.size
        out = np.zeros((n, *self.shape), np.float32) if out is None else out
        out[:, self.player_plane:] = 0.0
        c = 0
        for f in self.screen:
            _encode(screen[:, SCREEN_NAMES.index(f.name)], f, out[:, c:c + f.channels])
            c += f.channels
        m = minimap.shape[-1]
        rows = (np.arange(s) * m) // s  # nearest minimap pixel of each observation pixel
        for f in self.minimap:
            layer = minimap[:, MINIMAP_NAMES.index(f.name)]
            if m != s:
                layer = layer[:, rows][:, :, rows]
            _encode(layer, f, out[:, c:c + f.channels])
            c += f.channels
        flat = out[:, self.player_plane].reshape(n, s * s)
        flat[:, :N_PLAYER] = np.log1p(np.maximum(np.asarray(player, np.float64), 0))
        mask = out[:, self.mask_plane:].reshape(n, self.mask_planes * s * s)
        for w, ids in enumerate(available):
            mask[w, np.asarray(ids, np.int64)] = 1.0
        return out

    def available(self, obs: np.ndarray) -> np.ndarray:
        """bool (n, 573): the available functions recorded in observations ``obs`` ((n, C, S, S))."""
        n = len(obs)
        return obs[:, self.mask_plane:].reshape(n, -1)[:, :self.n_functions] > 0.5

    # -- action ---------------------------------------------------------------------------
    def arguments(self, action: Sequence[int], minimap_size: int | None = None) -> tuple[int, list]:
        """The function id and its argument values (pysc2's ``FunctionCall`` arguments) of ``action``;
        a minimap pixel of the S x S observation is scaled to a minimap of ``minimap_size``."""
        fid = int(action[0])
        m = self.size if minimap_size is None else int(minimap_size)
        args = []
        for a in FUNCTIONS[fid].args:
            v = int(action[1 + int(a.id)])
            if a.name in SPATIAL:
                x, y = v % self.size, v // self.size
                if a.name == "minimap" and m != self.size:
                    x, y = x * m // self.size, y * m // self.size
                args.append([x, y])
            else:
                args.append([v])
        return fid, args

    def call(self, action: Sequence[int], minimap_size: int | None = None) -> sc_actions.FunctionCall:
        fid, args = self.arguments(action, minimap_size)
        return sc_actions.FunctionCall(fid, args)


def _native_reward_only(part) -> None:
    if type(part).__name__ not in ("Native", "NativeReward", "Sparse"):
        raise ValueError(f"action_space=pysc2 learns from the game's own score: reward=native, not "
                         f"{type(part).__name__}")


class SC2LEEnv(GameSource, gym.Env):
    """One pysc2-style env (a factory ``random_seed -> env``, or an env) with :class:`Interface`'s
    observation and actions; the reward is the game's score.

    ``info``: ``score`` (this step's game reward), ``invalid`` (the call's function was not available:
    a no-op was sent), ``game_loop``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, sc2_env, interface: Interface, rebuild_on_seed: bool = True, render_mode: str | None = None):
        self._init_source(sc2_env, rebuild_on_seed)
        self.interface = interface
        self.render_mode = render_mode
        self.observation_space = gym.spaces.Box(0.0, np.inf, interface.shape, np.float32)
        self.action_space = gym.spaces.MultiDiscrete(list(interface.nvec))
        self._timestep = None

    def set_reward(self, part) -> None:
        _native_reward_only(part)

    def _obs(self, ts) -> np.ndarray:
        o = ts.observation
        screen = np.asarray(o["feature_screen"])[None]
        if screen.shape[-1] != self.interface.size:
            raise ValueError(f"the env renders a {screen.shape[-1]}-pixel screen, the interface expects "
                             f"{self.interface.size}")
        return self.interface.encode(screen, np.asarray(o["feature_minimap"])[None], np.asarray(o["player"])[None],
                                     [np.asarray(o["available_actions"])])[0]

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._build_for(seed)
        self._timestep = self._env.reset()[0]
        return self._obs(self._timestep), self._info(0.0, False)

    def step(self, action):
        if self._timestep is None:
            raise RuntimeError("SC2LEEnv.step() before reset()")
        minimap = int(np.asarray(self._timestep.observation["feature_minimap"]).shape[-1])
        call = self.interface.call(np.asarray(action).reshape(-1), minimap)
        invalid = int(call.function) not in self._timestep.observation["available_actions"]
        if invalid:
            call = sc_actions.FunctionCall(NO_OP, [])
        ts = self._env.step([call])[0]
        self._timestep = ts
        last = ts.step_type == StepType.LAST
        terminated = last and ts.discount == 0
        return self._obs(ts), float(ts.reward), terminated, last and not terminated, \
            self._info(float(ts.reward), invalid)

    def _info(self, score: float, invalid: bool) -> dict:
        loop = int(np.asarray(self._timestep.observation["game_loop"]).reshape(-1)[0])
        return {"score": score, "invalid": invalid, "game_loop": loop}

    def render(self):
        if self.render_mode != "rgb_array" or self._timestep is None or not hasattr(self._env, "render_rgb"):
            return None
        return self._env.render_rgb()


class BatchedSC2LEEnv(gym.vector.VectorEnv):
    """The worlds of one batched engine core (``world``, a ``BatchedWorld``) as a vector env with
    :class:`Interface`'s observation and actions: each world's call is checked against its available
    functions and carried out by the engine's own pysc2 call handling (``sc2hrl.engine.actions``),
    then all worlds advance together. Autoreset is disabled (the training loop resets finished worlds
    with ``reset(options={"reset_mask": ...})``). The minimap is drawn at ``minimap_size`` and
    resampled, as :class:`SC2LEEnv` does with the façade's."""

    def __init__(self, world, interface: Interface, minimap_size: int = 64):
        self.world, self.interface = world, interface
        world.auto_select = False
        world.auto_reset = False
        self.num_envs = world.n_worlds
        self.minimap_size = int(minimap_size)
        s = interface.size
        if world.screen_size != s:
            raise ValueError(f"the batched core renders {world.screen_size}-pixel screens, the interface {s}")
        self.single_observation_space = gym.spaces.Box(0.0, np.inf, interface.shape, np.float32)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self.single_action_space = gym.spaces.MultiDiscrete(list(interface.nvec))
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self._screen = np.zeros((self.num_envs, len(SCREEN_NAMES), s, s), np.int32)
        self._minimap = np.zeros((self.num_envs, len(MINIMAP_NAMES), self.minimap_size, self.minimap_size), np.int32)
        self._player = np.zeros((self.num_envs, N_PLAYER), np.int64)
        self._available: list = [[NO_OP]] * self.num_envs
        self._out = np.zeros((self.num_envs, *interface.shape), np.float32)
        self._cam = MINIMAP_NAMES.index("camera")

    def set_reward(self, part) -> None:
        _native_reward_only(part)

    def _observe(self, worlds: np.ndarray) -> np.ndarray:
        """Bring the observations of ``worlds`` (bool (n,)) up to date; all worlds' observations."""
        w_all = self.world
        unit_layers_batch(w_all, self.interface.size, self._screen, SCREEN_NAMES, worlds)
        m = self.minimap_size
        unit_layers_batch(w_all, m, self._minimap, MINIMAP_NAMES, worlds, minimap=True)
        for w in np.flatnonzero(worlds):
            self._minimap[w, self._cam] = engine_observation.camera_layer(m, tuple(w_all.camera[w]))
            self._player[w] = engine_observation.player_vector(w_all, int(w))
            self._available[w] = engine_actions.available_actions(w_all, int(w))
        idx = np.flatnonzero(worlds)
        if len(idx):
            self._out[idx] = self.interface.encode(self._screen[idx], self._minimap[idx], self._player[idx],
                                                   [self._available[w] for w in idx])
        return self._out.copy()

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        mask = (options or {}).get("reset_mask")
        if seed is not None:
            self.world.rngs = [np.random.default_rng([int(seed), i]) for i in range(self.num_envs)]
        worlds = np.ones(self.num_envs, bool) if mask is None else np.asarray(mask, bool)
        self.world.reset(np.flatnonzero(worlds))
        self.world.observe_fog(worlds)
        obs = self._observe(worlds)
        return obs, self._infos(np.zeros(self.num_envs), np.zeros(self.num_envs, bool))

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.int64).reshape(self.num_envs, -1)
        s, m, world = self.interface.size, self.minimap_size, self.world
        invalid = np.zeros(self.num_envs, bool)
        for w in range(self.num_envs):
            if world.done[w]:
                continue
            fid, args = self.interface.arguments(actions[w], m)
            if fid not in self._available[w]:
                invalid[w] = True
                continue
            engine_actions.apply(world, w, fid, args, s, m)
        running = ~world.done
        before = world.score.copy()
        world.advance(world.step_mul)
        world.observe_fog()
        rewards = np.where(running, world.score - before, 0).astype(np.float32)
        done = world.done & running
        terminated = done & world.map_ended
        truncated = done & ~world.map_ended
        obs = self._observe(running)
        return obs, rewards, terminated, truncated, self._infos(rewards.astype(np.float64), invalid)

    def _infos(self, scores: np.ndarray, invalid: np.ndarray) -> dict:
        return {"score": scores, "_score": np.ones(self.num_envs, bool), "invalid": invalid,
                "_invalid": np.ones(self.num_envs, bool)}

    def close_extras(self, **kwargs):
        pass
