"""Many embedded minigame worlds as one gymnasium vector env, stepped by the batched core.

``env.num_envs=16 env.batched=true`` (embedded backend only) trains on one
:class:`~sc2hrl.engine.BatchedWorld` holding all worlds instead of 16 separate pysc2 façades.
The parts, the scenes, the infos and the end rule are the façade's (``sc2hrl.envs.scene``); what
the façade does through pysc2 calls is done here with core commands: the army is selected before
every step (``auto_select``; on the façade the env issues ``select_army`` itself when needed), an
action's target pixel becomes ``CMD_MOVE`` (``CMD_ATTACK`` for ``Attack_screen``) and no army on
screen a no-op. Autoreset is disabled, as for the training loop's other vector envs: a finished
world keeps its last screen until ``reset(options={"reset_mask": ...})``. With ``info_screen`` every
step's and reset's info also holds ``screen`` (all worlds' raw feature screens, (n, 27, S, S); the
buffer of the next step, so read it before stepping again) and ``army_xy`` (per world), as the
façades' infos do: the HDRLN agent's options act from them. With ``info_scene`` the infos hold
``army_xy``, ``target_xy`` (per world; the map's target rule) and ``action_space``, as every façade
step's info does: the scripted experts of supervised episodes act from them.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from pysc2.lib import features

from sc2hrl.engine import BatchedWorld, camera, core
from sc2hrl.engine import observation as engine_observation
from sc2hrl.engine.functions import ATTACK_SCREEN, MOVE_SCREEN, SCREEN_FUNCTIONS
from sc2hrl.engine.render_features import unit_layers_batch
from sc2hrl.engine.units import SELF
from sc2hrl.envs import observations as ob
from sc2hrl.envs.action_spaces import ActionSpace
from sc2hrl.envs.rewards import Reward
from sc2hrl.envs.scene import MinigameParts, episode_end

SCREEN_NAMES = features.ScreenFeatures._fields
# the core command of each pysc2 function an action space can call (by function id)
COMMANDS = {MOVE_SCREEN: core.CMD_MOVE, ATTACK_SCREEN: core.CMD_ATTACK}


class BatchedMinigameEnv(MinigameParts, gym.vector.VectorEnv):
    """``num_envs`` worlds of one embedded map with the MinigameEnv parts, as a VectorEnv."""

    def __init__(self, map_name: str, num_envs: int, screen_size: int = 64, step_mul: int = 8,
                 game_steps_per_episode: int | None = None, observation: ob.Observation | None = None,
                 action_space: ActionSpace | None = None, reward: Reward | None = None,
                 target: str | None = None, seed: int | None = None, info_screen: bool = False,
                 info_scene: bool = False, select_step_mul: int = 1):
        self.map_name, self.num_envs = map_name, int(num_envs)
        self.info_screen, self.info_scene = bool(info_screen), bool(info_scene)
        self.select_step_mul = int(select_step_mul)
        self.world = BatchedWorld(map_name, n_worlds=self.num_envs, seed=seed, screen_size=screen_size,
                                  step_mul=step_mul, episode_loops=game_steps_per_episode or None,
                                  auto_reset=False, auto_select=True)
        self._screens = np.zeros((self.num_envs, len(SCREEN_NAMES), screen_size, screen_size), np.int32)
        self._scenes = [{"army_xy": None, "target_xy": None} for _ in range(self.num_envs)]
        self._feature_units: dict[int, np.ndarray] = {}  # per world, this step's (feature_units)
        self._drawn = False  # no screen yet: the setters have no scene to locate
        self._turns = np.zeros(self.num_envs, np.int64)
        self._had_army = np.zeros(self.num_envs, bool)
        self._init_parts(screen_size, map_name, target, observation, action_space, reward)

    # -- parts (the façade's setters, plus what the core must know of them) ----------------
    def _spaces(self) -> None:
        if hasattr(self, "observation"):
            self.single_observation_space = self.observation.space
            self.observation_space = gym.vector.utils.batch_space(self.observation.space, self.num_envs)
        if hasattr(self, "actions"):
            self.single_action_space = gym.spaces.Discrete(self.actions.n)
            self.action_space = gym.spaces.MultiDiscrete([self.actions.n] * self.num_envs)

    def set_observation(self, part: ob.Observation) -> None:
        super().set_observation(part)
        self._obs = None  # the next reset or step reduces every screen with the new part

    def set_action_space(self, part: ActionSpace) -> None:
        for function in getattr(part, "functions", [part.function]):  # TargetActions: several
            if SCREEN_FUNCTIONS[function] not in COMMANDS:
                supported = sorted(f for f, i in SCREEN_FUNCTIONS.items() if i in COMMANDS)
                raise ValueError(f"env.batched supports {supported}, not action_space.function={function}")
        super().set_action_space(part)
        # per-unit control and unit commands: this env selects (the unit in turn, or the army again after
        # it) as the façade does; per unit, no unit is selected as a whole any more
        self.world.auto_select = not self.turns
        if self.actions.per_unit:
            self.world.selected[:] = False
        if self._drawn:  # a new part may read the army where the old one did not
            self._locate()

    def set_reward(self, part: Reward) -> None:
        super().set_reward(part)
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
        self._had_army[worlds] = self._own_on_screen()[worlds]
        return self._observations(drawn), self._infos(np.zeros(self.num_envs))

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.int64)
        commands = np.zeros((self.num_envs, 3), np.int64)
        # per world, whether its command goes to the unit in turn alone (per unit: every command)
        if self.actions.unit_commands:
            unit = np.array([self.actions.is_unit(int(a)) for a in actions], bool)
        else:
            unit = np.ones(self.num_envs, bool) if self.actions.per_unit else None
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
        # the playable area lies inside the camera: no own pixel on screen is no own unit
        own = self._own_on_screen()
        self._had_army |= own
        terminated, truncated = episode_end(dones, self._had_army, own)
        return self._observations(), rewards, terminated, truncated, self._infos(scores.astype(np.float64))

    def close_extras(self, **kwargs):
        pass

    # -- the per-world accessors the channels read ---------------------------------------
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

    def scene(self, w: int) -> dict:
        """World ``w``'s scene of the latest observation (``sc2hrl.envs.scene``)."""
        return self._scenes[w]

    # -- select, command, read ------------------------------------------------------------
    def _own_on_screen(self) -> np.ndarray:
        return (self._screens[:, ob.PLAYER_RELATIVE] == SELF).any(axis=(1, 2))

    def _turn_slots(self) -> np.ndarray:
        """Per world, the unit slot whose turn it is (own army in the order of their tags), -1: none."""
        army, slots = self.world.own_army(), np.full(self.num_envs, -1, np.int64)
        for w in range(self.num_envs):
            own = self._own_slots(army, w)
            if own.size:
                slots[w] = own[self._turns[w] % own.size]
        return slots

    def _own_slots(self, army: np.ndarray, w: int) -> np.ndarray:
        """World ``w``'s own army slots in the order of their tags."""
        own = np.flatnonzero(army[w])
        return own[np.argsort(self.world.tag[w, own], kind="stable")]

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
        """The vector info: the game's score per world, and the façades' scene entries where a part or
        ``info_screen`` / ``info_scene`` asks for them (one list entry per world)."""
        infos = {"score": scores}
        if self.info_screen:
            infos["screen"] = self._screens
        keys = ["army_xy"] if self.info_screen or self.info_scene else []
        if self.actions.unit_commands:  # the unit in turn's pixel and the other own units' (the façade's infos)
            keys += ["unit_xy", "others_xy"]
        if self.info_scene:
            keys += ["target_xy"]
        if keys:
            per_world = [self.scene_info(scene) for scene in self._scenes]
            infos.update({k: [i[k] for i in per_world] for k in keys})
        if self.info_scene:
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
        """The scenes of ``worlds``, as far as a part reads them."""
        target = self.reward.uses_scene or self.info_scene
        army = (self.actions.needs_army or self.actions.needs_enemies or target or self.info_screen or self.turns)
        if not (army or self.reward.uses_damage):
            return
        damage = self.world.damage if self.reward.uses_damage else None
        all_army = self.world.own_army() if self.turns else None
        for w in range(self.num_envs) if worlds is None else np.flatnonzero(worlds):
            own = self._own_pixels(all_army, w) if self.turns else None
            self._scenes[w] = self.read_scene(self._screens[w], own, int(self._turns[w]),
                                              None if damage is None else (float(damage[w, 0]), float(damage[w, 1])),
                                              army=army, target=target)

    def _own_pixels(self, army: np.ndarray, w: int) -> np.ndarray:
        """(n, 2) pixel centres of world ``w``'s own army in the order of their tags, as the façade reads
        them from ``feature_units``."""
        slots = self._own_slots(army, w)
        px, py = camera.world_to_screen_px(self.world.pos[w, slots, 0], self.world.pos[w, slots, 1],
                                           self.geometry.size)
        return np.stack([px, py], axis=1) + 0.5

    def _observations(self, worlds: np.ndarray | None = None) -> np.ndarray:
        """The observations of all worlds, reducing again only the screens of ``worlds`` (bool
        mask; None: all): a reset of the few worlds that ended keeps the others' observations."""
        if worlds is None or self._obs is None:  # set_observation clears it
            self._obs = self.observation.batch(self._screens)
        elif worlds.any():
            self._obs[worlds] = self.observation.batch(self._screens[worlds])
        return self._obs.copy()
