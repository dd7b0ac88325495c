"""``action_space.target_channel=true``: the enemy the last Attack_screen click landed on, where it is now.

A squad that stutter-steps on DefeatRoaches replaces its attack order with a move at every step back,
and must click its target again when it fires again. Which roach it clicks decides the fight: the
scripted ``KiteExpert`` firing at the weakest roach scores 61.06 on 100 batched test worlds when it
sees the hit points in the 4 levels of the observation's HP channel and breaks the ties by unit slot,
59.51 when it breaks them towards the roach it clicked last, and 38.67 when it breaks them at random
every step (``benchmarks/dr_memory.py``, ``benchmarks/results/dr_memory.md``): what a focus-firing squad
needs is a choice that stays put, which a network that sees no unit slots gets from a memory of its
target. The feature screen holds none, and the order channel (the cell of the last click) loses it as
the roach walks off that cell. This wrapper appends one 0/1 channel that marks, at every step, the cell where
the unit the last Attack_screen click landed on stands now: the enemy nearest to the click's pixel
within its radius plus one pixel (the engine's "unit under the cursor" lookup, up to the pixels'
rounding), followed by its tag in pysc2's ``feature_units``. A click on empty ground (an attack-move)
clears it, and so do the unit's death and a reset; a no-op or a Move (the grid's retreat) keeps it.
It is the agent's own previous action and the feature units, so it means the same on the embedded
engine and on the real game (one env needs ``env.use_feature_units=true``).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from sc2hrl.envs.order_channel import StackedChannels, VectorStackedChannels, draw_pixel, with_channels

NONE = -1  # no tracked unit


class Enemies:
    """The enemies of one observation: their tags (int64: the real game's are 64-bit) and their
    pixel ``(x, y)`` and radius rows, from pysc2 ``feature_units``."""

    def __init__(self, feature_units=None):
        from pysc2.lib.features import FeatureUnit as FU

        from sc2hrl.envs.weapon_channel import ENEMY

        units = np.zeros((0, len(FU)), np.int64) if feature_units is None else np.asarray(feature_units)
        units = units[units[:, FU.alliance] == ENEMY] if len(units) else units[:0]
        self.tags = units[:, FU.tag].astype(np.int64)
        self.xyr = units[:, [FU.x, FU.y, FU.radius]].astype(np.float64)

    def __len__(self) -> int:
        return len(self.tags)


class TargetMarks:
    """Which enemy a click lands on, and the observation-sized mark of a tracked one."""

    def __init__(self, base):
        from sc2hrl.envs.action_spaces import FUNCTION_IDS  # it imports this module

        actions = base.actions
        self.attack = FUNCTION_IDS["Attack_screen"]
        attacks = any(actions.function_of(i) == self.attack for i in range(actions.n))
        if not attacks or getattr(actions, "needs_army", True):
            raise ValueError("action_space.target_channel needs a grid space whose clicks are "
                             f"Attack_screen (action_space.function=Attack_screen), not {type(actions).__name__} "
                             f"with {getattr(actions, 'function_id', '?')}")
        self.base = base
        self._none = np.zeros(self.shape, np.uint8)  # the mark without a target, shared (never written)

    @property
    def shape(self) -> tuple[int, int]:
        part = self.base.observation
        return part.height, part.width

    def clicked(self, index: int, tag: int, enemies: Enemies, screen=None) -> int:
        """The tracked tag after action ``index`` in a state with ``enemies`` (and feature ``screen``, which
        a snapping grid reads): the enemy under an Attack_screen click (NONE when it lands on none);
        ``tag`` unchanged by any other action."""
        actions = self.base.actions
        pixel = actions.target(int(index), None, None, screen)
        if pixel is None or actions.function_of(int(index)) != self.attack:
            return tag
        if not len(enemies):
            return NONE
        d = np.hypot(enemies.xyr[:, 0] - pixel[0], enemies.xyr[:, 1] - pixel[1])
        k = int(np.argmin(d))
        return int(enemies.tags[k]) if d[k] <= enemies.xyr[k, 2] + 1.0 else NONE

    def mark(self, tag: int, enemies: Enemies) -> tuple[int, np.ndarray]:
        """(the tag, NONE once that unit is gone; the 0/1 mark of its cell, zeros without one)."""
        if tag != NONE:
            rows = np.flatnonzero(enemies.tags == tag)
            if len(rows):
                x, y = enemies.xyr[rows[0], :2]
                return tag, draw_pixel(self.base.observation, (x, y))
        return NONE, self._none


class TargetChannel(StackedChannels):
    """One MinigameEnv whose observations end with the mark of the last attacked enemy."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        if not hasattr(env.unwrapped, "feature_units"):
            raise ValueError(f"action_space.target_channel=true needs a minigame env, not {type(env.unwrapped).__name__}")
        self.marks = TargetMarks(env.unwrapped)
        self.observation_space = with_channels(env.observation_space, 1, 1)
        self.tag, self.enemies = NONE, Enemies()

    def reset(self, **kwargs):
        self.tag = NONE
        return super().reset(**kwargs)

    def step(self, action):
        screen = self.env.unwrapped.screen() if self.marks.base.actions.needs_screen else None
        self.tag = self.marks.clicked(action, self.tag, self.enemies, screen)
        return super().step(action)

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        self.enemies = Enemies(self.env.unwrapped.feature_units())
        self.tag, mark = self.marks.mark(self.tag, self.enemies)
        return np.concatenate([obs, mark[None].astype(obs.dtype)], axis=0)


class VectorTargetChannel(VectorStackedChannels):
    """The same for the batched engine core: one tracked enemy per world; a
    ``reset(options={"reset_mask": m})`` clears only the worlds it resets."""

    def __init__(self, envs: gym.vector.VectorEnv):
        super().__init__(envs)
        if not hasattr(envs.unwrapped, "feature_units"):
            raise ValueError(f"action_space.target_channel=true needs minigame envs (env.batched=true or one env), "
                             f"not {type(envs.unwrapped).__name__}")
        self.marks = TargetMarks(envs.unwrapped)
        self.single_observation_space = with_channels(envs.single_observation_space, 1, 1)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self.tags = np.full(self.num_envs, NONE, np.int64)
        self.enemies = [Enemies()] * self.num_envs

    def reset(self, *, seed=None, options=None):
        mask = (options or {}).get("reset_mask")
        self.tags[slice(None) if mask is None else np.asarray(mask, bool)] = NONE
        return super().reset(seed=seed, options=options)

    def step(self, actions):
        base = self.env.unwrapped
        for w, a in enumerate(np.asarray(actions).reshape(-1)):
            screen = base.screen(w) if base.actions.needs_screen else None
            self.tags[w] = self.marks.clicked(a, int(self.tags[w]), self.enemies[w], screen)
        return super().step(actions)

    def _stack(self, obs: np.ndarray, info: dict) -> np.ndarray:
        base = self.env.unwrapped
        self.enemies = [Enemies(base.feature_units(w)) for w in range(self.num_envs)]
        marks = []
        for w in range(self.num_envs):
            self.tags[w], mark = self.marks.mark(int(self.tags[w]), self.enemies[w])
            marks.append(mark)
        return np.concatenate([obs, np.stack(marks)[:, None].astype(obs.dtype)], axis=1)


def add_target_channel(env):
    """Wrap ``env`` (one env or a vector env) with its attacked-target channel."""
    return VectorTargetChannel(env) if isinstance(env, gym.vector.VectorEnv) else TargetChannel(env)
