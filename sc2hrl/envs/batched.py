"""Many embedded minigame worlds as one gymnasium vector env, stepped by the batched core.

``env.num_envs=16 env.batched=true`` (embedded backend only) trains on one
:class:`~sc2hrl.engine.BatchedWorld` holding all worlds instead of 16 separate pysc2 façades.
The MinigameEnv parts are reused unchanged (observation reduction, action space, reward,
target rule) on each world's feature screen; what the façade would do through pysc2 calls is
done with core commands: the army is selected before every step (``auto_select``; on the façade
the env issues ``select_army`` itself when needed), an action's target pixel becomes
``CMD_MOVE`` (``CMD_ATTACK`` for ``Attack_screen``) and no army on screen a no-op.
Autoreset is disabled, as for the training loop's other vector envs: a finished world keeps its
last screen until ``reset(options={"reset_mask": ...})``. With ``info_screen`` every step's and
reset's info also holds ``screen`` (all worlds' raw feature screens, (n, 27, S, S); the buffer of
the next step, so read it before stepping again) and ``army_xy`` (per world), as the façades'
infos do: the HDRLN agent's options act from them. With ``info_scene`` the infos hold
``army_xy``, ``target_xy`` (per world; the map's target rule) and ``action_space``, as every
façade step's info does: the scripted experts of supervised episodes act from them.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from pysc2.lib import features  # noqa: E402

from sc2hrl import pysc2_compat  # noqa: F401 - before pysc2
from sc2hrl.engine import (
    BatchedWorld,  # noqa: E402
    camera,  # noqa: E402
    core,  # noqa: E402
)
from sc2hrl.engine import observation as engine_observation  # noqa: E402
from sc2hrl.engine.render_features import unit_layers_batch  # noqa: E402
from sc2hrl.envs import observations as ob  # noqa: E402
from sc2hrl.envs.action_spaces import FUNCTION_IDS, ActionSpace, CompassActions  # noqa: E402
from sc2hrl.envs.maps import default_target  # noqa: E402
from sc2hrl.envs.rewards import Reward, Sparse  # noqa: E402

SCREEN_NAMES = features.ScreenFeatures._fields
PLAYER_RELATIVE = SCREEN_NAMES.index("player_relative")
# the core command of each pysc2 function an action space can call (by function id)
COMMANDS = {FUNCTION_IDS["Move_screen"]: core.CMD_MOVE, FUNCTION_IDS["Attack_screen"]: core.CMD_ATTACK}


class BatchedMinigameEnv(gym.vector.VectorEnv):
    """``num_envs`` worlds of one embedded map with the MinigameEnv parts, as a VectorEnv."""

    def __init__(self, map_name: str, num_envs: int, screen_size: int = 64, step_mul: int = 8,
                 game_steps_per_episode: int | None = None, observation: ob.Observation | None = None,
                 action_space: ActionSpace | None = None, reward: Reward | None = None,
                 target: str | None = None, seed: int | None = None, info_screen: bool = False,
                 info_scene: bool = False):
        self.map_name, self.num_envs = map_name, int(num_envs)
        self.info_screen, self.info_scene = bool(info_screen), bool(info_scene)
        self.world = BatchedWorld(map_name, n_worlds=self.num_envs, seed=seed, screen_size=screen_size,
                                  step_mul=step_mul, episode_loops=game_steps_per_episode or None,
                                  auto_reset=False, auto_select=True)
        self.geometry = ob.ScreenGeometry(int(screen_size))
        self.target_rule = ob.TARGETS[getattr(target, "value", target) or default_target(map_name)]
        self._screens = np.zeros((self.num_envs, len(SCREEN_NAMES), screen_size, screen_size), np.int32)
        self._scenes = [{"army_xy": None, "target_xy": None} for _ in range(self.num_envs)]
        self._feature_units: dict[int, np.ndarray] = {}  # per world, this step's (feature_units)
        self._drawn = False  # no screen yet: the setters have no scene to locate
        self.per_unit, self.select_step_mul = False, 1  # action_space.per_unit (MinigameEnv.set_per_unit)
        self._turns = np.zeros(self.num_envs, np.int64)
        self.set_observation(observation or ob.UnitLayer())
        self.set_action_space(action_space or CompassActions())
        self.set_reward(reward or Sparse())

    # -- parts (the same setters as MinigameEnv, so action_space= / reward= options apply) ----
    def set_observation(self, part: ob.Observation) -> None:
        self.observation = part.bind(self.geometry)
        self._obs = None  # the next reset or step reduces every screen with the new part
        self.single_observation_space = part.space
        self.observation_space = gym.vector.utils.batch_space(part.space, self.num_envs)

    def set_action_space(self, part: ActionSpace) -> None:
        for function in getattr(part, "functions", [part.function]):  # TargetActions: several
            if FUNCTION_IDS[function] not in COMMANDS:
                supported = sorted(f for f, i in FUNCTION_IDS.items() if i in COMMANDS)
                raise ValueError(f"env.batched supports {supported}, not action_space.function={function}")
        self.actions = part.bind(self.geometry)
        # unit commands: this env selects (the unit in turn, or the army again after it) as the façade does
        self.world.auto_select = not (self.per_unit or self.actions.unit_commands)
        self.single_action_space = gym.spaces.Discrete(part.n)
        self.action_space = gym.spaces.MultiDiscrete([part.n] * self.num_envs)
        if self._drawn:  # a new part may read the army where the old one did not
            self._locate()

    def set_reward(self, part: Reward) -> None:
        self.reward = part
        if self._drawn:
            self._locate()

    def set_per_unit(self, on: bool = True, select_step_mul: int = 1) -> None:
        """``action_space.per_unit``, as :meth:`MinigameEnv.set_per_unit`: each step selects the own
        unit in turn alone (``select_step_mul`` game loops, as the façade's ``select_point``), then
        commands it; the army is no longer selected as a whole before every step."""
        self.per_unit, self.select_step_mul = bool(on), int(select_step_mul)
        self.world.auto_select = not (self.per_unit or self.actions.unit_commands)
        if self.per_unit:
            self.world.selected[:] = False
        if self._drawn:
            self._locate()

    # -- vector env API ------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        mask = (options or {}).get("reset_mask")
        if seed is not None:
            self.world.rngs = [np.random.default_rng([int(seed), i]) for i in range(self.num_envs)]
        worlds = np.arange(self.num_envs) if mask is None else np.flatnonzero(mask)
        self.world.reset(worlds)
        self._turns[worlds] = 0
        drawn = np.zeros(self.num_envs, bool)
        drawn[worlds] = True
        self._render(drawn)
        return self._observations(drawn), self._infos(np.zeros(self.num_envs))

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.int64)
        commands = np.zeros((self.num_envs, 3), np.int64)
        # per world, whether its command goes to the unit in turn alone (per unit: every command)
        if self.actions.unit_commands:
            unit = np.array([self.actions.is_unit(int(a)) for a in actions], bool)
        else:
            unit = np.ones(self.num_envs, bool) if self.per_unit else None
        for w, a in enumerate(actions):
            target = self.actions.target(int(a), self._scenes[w]["army_xy"], self._scenes[w].get("enemy_xy"),
                                         self.screen(w) if self.actions.needs_screen else None)
            if target is not None:
                commands[w] = (COMMANDS[self.actions.function_of(int(a))], *target)
        before = list(self._scenes)
        selected = 0.0 if unit is None else self._select(commands, unit)
        scores, dones = self.world.step(commands)
        scores = scores + selected
        if unit is None:
            self._turns += 1
        else:  # the turn passes on a command to the unit
            self._turns[unit] += 1
        self._render()
        if self.reward.uses_scene or self.reward.uses_damage:
            rewards = np.array([self.reward(float(scores[w]), before[w], self._scenes[w], self.geometry.diagonal)
                                for w in range(self.num_envs)], np.float32)
        else:
            rewards = np.asarray(scores, np.float32)
        # all own units dead: no own pixel on screen (the playable area lies inside the camera)
        own = self._screens[:, PLAYER_RELATIVE] == ob.SELF
        terminated = dones & ~own.any(axis=(1, 2))
        truncated = dones & ~terminated
        return self._observations(), rewards, terminated, truncated, self._infos(scores.astype(np.float64))

    def close_extras(self, **kwargs):
        pass

    # -- helpers -------------------------------------------------------------------------
    def _turn_slots(self) -> np.ndarray:
        """Per world, the unit slot whose turn it is (own army in the order of their tags), -1: none."""
        army, slots = self.world.own_army(), np.full(self.num_envs, -1, np.int64)
        for w in range(self.num_envs):
            own = np.flatnonzero(army[w])
            if own.size:
                own = own[np.argsort(self.world.tag[w, own], kind="stable")]
                slots[w] = own[self._turns[w] % own.size]
        return slots

    def _select(self, commands: np.ndarray, unit: np.ndarray) -> np.ndarray:
        """Before the commands, as the façade's ``select_point`` / ``select_army``: the worlds commanding
        the unit in turn (``unit``; per unit: every world) select it alone, the worlds commanding the army
        with one of its units unselected (after a unit command) select the army whole, all in
        ``select_step_mul`` loops; returns the score those loops earned. Only the worlds that select
        spend the loops (a no-op issues no selection on the façade)."""
        slots, army = self._turn_slots(), self.world.own_army()
        acting = (commands[:, 0] != core.NOOP) & ~self.world.done
        one = acting & unit & (slots >= 0)
        whole = acting & ~unit & (army & ~self.world.selected).any(axis=1)
        if not (one.any() or whole.any()):
            return np.zeros(self.num_envs, np.float32)
        self.world.selected[one] = False
        self.world.selected[np.flatnonzero(one), slots[one]] = True
        self.world.select_army_all(whole)
        before = self.world.score.copy()
        self.world.advance(self.select_step_mul, worlds=one | whole)
        return (self.world.score - before).astype(np.float32)

    def _infos(self, scores: np.ndarray) -> dict:
        """The vector info: the game's score per world, and with ``info_screen`` the raw screens
        and army positions the façades' infos carry."""
        infos = {"score": scores}
        if self.info_screen:
            infos["screen"] = self._screens
        if self.info_screen or self.info_scene:
            infos["army_xy"] = [scene["army_xy"] for scene in self._scenes]
        if self.actions.unit_commands:  # the unit in turn's pixel and the other own units' (the façade's infos)
            infos["unit_xy"] = [scene.get("unit_xy") for scene in self._scenes]
            infos["others_xy"] = [scene.get("others_xy", []) for scene in self._scenes]
        if self.info_scene:
            infos["target_xy"] = [scene["target_xy"] for scene in self._scenes]
            infos["action_space"] = [self.actions] * self.num_envs
        return infos

    def _render(self, worlds: np.ndarray | None = None) -> None:
        """Draw the feature screens of ``worlds`` (bool mask; None: all) in one pass, and locate
        army and target on them where the action space or the reward reads them."""
        unit_layers_batch(self.world, self.geometry.size, self._screens, SCREEN_NAMES, worlds)
        self._drawn = True
        self._feature_units = {}  # the worlds moved: feature_units is built again, once per world and step
        self._locate(worlds)

    def _locate(self, worlds: np.ndarray | None = None) -> None:
        """The scenes (army and target pixels) of ``worlds``, where a part reads them."""
        target_needed = self.reward.uses_scene or self.info_scene
        enemy_needed = self.actions.needs_enemies
        units = self.actions.unit_commands
        army_needed = (self.actions.needs_army or enemy_needed or target_needed or self.info_screen or self.per_unit
                       or units)
        damage = self.world.damage if self.reward.uses_damage else None
        if not (army_needed or self.reward.uses_damage):
            return
        turn, others = self._turn_pixels() if self.per_unit or units else (None, None)
        for w in range(self.num_envs) if worlds is None else np.flatnonzero(worlds):
            screen = self._screens[w]
            if self.per_unit:
                army = turn[w]
            else:
                army = ob.army_position(screen) if army_needed else None
            target = self.target_rule(screen, army) if target_needed else None
            self._scenes[w] = {"army_xy": None if army is None else tuple(map(float, army)),
                               "target_xy": None if target is None else tuple(map(float, target)),
                               "damage": None if damage is None else (float(damage[w, 0]), float(damage[w, 1]))}
            if enemy_needed:
                enemy = ob.enemy_position(screen)
                self._scenes[w]["enemy_xy"] = None if enemy is None else tuple(map(float, enemy))
            if others is not None:
                self._scenes[w]["others_xy"] = others[w]
            if units:
                self._scenes[w]["unit_xy"] = None if turn[w] is None else tuple(map(float, turn[w]))

    def screen(self, w: int) -> np.ndarray:
        """World ``w``'s feature screen of the latest observation (the layers in pysc2's order, as far as
        ``SCREEN_NAMES`` goes), the one its next action is chosen on."""
        return self._screens[w]

    def feature_units(self, w: int) -> np.ndarray:
        """World ``w``'s units as pysc2's ``feature_units`` lists them (what a façade's observation holds);
        built once per step and world, shared by the channels that read it (weapon-ready, target)."""
        if w not in self._feature_units:
            self._feature_units[w] = engine_observation.feature_units(self.world, w, self.geometry.size)
        return self._feature_units[w]

    def army_pixels(self) -> list:
        """Per world, the army's pixel (continuous; per unit: the unit in turn), None: no army."""
        return [scene["army_xy"] for scene in self._scenes]

    def other_pixels(self) -> list:
        """Per world, the pixels of the own units whose turn it is not (per unit; else empty)."""
        return [scene.get("others_xy", []) for scene in self._scenes]

    def _turn_pixels(self) -> tuple[list, list]:
        """Per world, the centre of the pixel of the unit whose turn is next (None: no unit) and those
        of the other own units, as the façade reads them from ``feature_units``."""
        slots, army = self._turn_slots(), self.world.own_army()
        turn, others = [None] * self.num_envs, [[] for _ in range(self.num_envs)]
        size = self.geometry.size
        for w in np.flatnonzero(slots >= 0):
            px, py = camera.world_to_screen_px(self.world.pos[w, army[w], 0], self.world.pos[w, army[w], 1], size)
            for slot, x, y in zip(np.flatnonzero(army[w]), px, py):
                if slot == slots[w]:
                    turn[w] = np.array([x + 0.5, y + 0.5])
                else:
                    others[w].append((float(x) + 0.5, float(y) + 0.5))
        return turn, others

    def _observations(self, worlds: np.ndarray | None = None) -> np.ndarray:
        """The observations of all worlds, reducing again only the screens of ``worlds`` (bool
        mask; None: all): a reset of the few worlds that ended keeps the others' observations."""
        if worlds is None or self._obs is None:  # set_observation clears it
            self._obs = self.observation.batch(self._screens)
        elif worlds.any():
            self._obs[worlds] = self.observation.batch(self._screens[worlds])
        return self._obs.copy()
