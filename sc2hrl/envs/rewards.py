"""Rewards of :class:`~sc2hrl.envs.minigame.MinigameEnv` (the ``reward`` config group).

All distances are in screen pixels between the army's centre ``m`` and the current target ``t``
(beacon, nearest shard, weakest roach; see ``info``), normalised by the diagonal ``D`` of the
playable pixel rectangle (71.6 px at screen 64), so a normalised distance lies in [0, 1].
``score`` is the game's own reward this step (the change of ``score_cumulative[0]``).

- :class:`Sparse`: ``r = score``.
- :class:`Distance`: ``r = score - weight * |m' - t'| / D`` (the report's grid-agent reward:
  the normalised negative distance added each step).
- :class:`Combat`: ``r = score + dealt * dD - taken * dT``, with ``dD`` and ``dT`` the hit
  points the player's units dealt and took this step (pysc2's ``score_by_vital``, life row; the
  real game fills it too): pays for a fight as it happens, not only when a unit dies.
- :class:`Diff`: ``r = score + weight * (|m - t'| - |m' - t'|) / D``: the distance travelled
  towards the target this step (the report's compass-agent reward). Both distances are to the
  *current* target ``t'``, so a respawned beacon causes no jump. With ``weight = 1`` it is (up to
  gamma) potential-based shaping with potential ``-|m - t| / D`` and leaves the optimal policy
  unchanged; :class:`Distance` is not and can pay for hovering next to a beacon.

When the army or the target is not on screen the shaping term is 0. The ``sparse``,
``distance`` and ``diff`` functions are the config options (``env -> env``).
"""

from __future__ import annotations

import math

from sc2hrl.envs.parts import install_part


def _dist(a, b) -> float | None:
    if a is None or b is None:
        return None
    return math.hypot(a[0] - b[0], a[1] - b[1])


class Reward:
    """Base: ``__call__(score, before, after, diagonal) -> float``.

    ``before`` and ``after`` are the env's scene dicts (``army_xy``, ``target_xy``) of the
    previous and the new observation, with ``damage`` = (dealt, taken) so far this episode.
    ``uses_scene``: whether it reads army and target (the batched env locates them on screen only
    for the parts that need them); ``uses_damage``: whether it reads ``damage``.
    """

    uses_scene = True
    uses_damage = False

    def __call__(self, score: float, before: dict, after: dict, diagonal: float) -> float:
        raise NotImplementedError


class Sparse(Reward):
    """The game's score change."""

    uses_scene = False

    def __call__(self, score, before, after, diagonal):
        return float(score)


class Distance(Reward):
    """Score minus ``weight`` times the normalised army-target distance after the step."""

    def __init__(self, weight: float = 1.0):
        self.weight = float(weight)

    def __call__(self, score, before, after, diagonal):
        d = _dist(after["army_xy"], after["target_xy"])
        return float(score) - (self.weight * d / diagonal if d is not None else 0.0)


class Diff(Reward):
    """Score plus ``weight`` times the normalised distance travelled towards the current target.

    ``normaliser``: the pixel distance that counts as 1 (None: the playable diagonal ``D``, so a
    step pays at most about +-0.042 at screen 64). The report's scale, "about +1 per step moving
    straight towards the beacon", is ``normaliser`` = the pixels a marine walks per agent step:
    1.125 world units at step_mul 8 (FACTS section 2) = 3.0 pixels on a 64-pixel screen.
    """

    def __init__(self, weight: float = 1.0, normaliser: float | None = None):
        if normaliser is not None and not normaliser > 0:
            raise ValueError(f"reward.normaliser must be > 0 (pixels) or null (the diagonal), got {normaliser}")
        self.weight = float(weight)
        self.normaliser = None if normaliser is None else float(normaliser)

    def __call__(self, score, before, after, diagonal):
        d0 = _dist(before["army_xy"], after["target_xy"])
        d1 = _dist(after["army_xy"], after["target_xy"])
        if d0 is None or d1 is None:
            return float(score)
        return float(score) + self.weight * (d0 - d1) / (self.normaliser or diagonal)


class Combat(Reward):
    """Score plus ``dealt`` per hit point of damage dealt minus ``taken`` per hit point taken.

    The defaults price damage at the game's own exchange rate on DefeatRoaches: a roach's 145 HP
    are worth its +10 (``dealt`` = 10 / 145), a marine's 45 HP its -1 (``taken`` = 1 / 45).
    """

    uses_scene = False
    uses_damage = True

    def __init__(self, dealt: float = 10 / 145, taken: float = 1 / 45):
        if dealt < 0 or taken < 0:
            raise ValueError(f"reward.dealt and reward.taken must be >= 0, got {dealt} and {taken}")
        self.dealt, self.taken = float(dealt), float(taken)

    def __call__(self, score, before, after, diagonal):
        d0, d1 = before.get("damage"), after.get("damage")
        if d0 is None or d1 is None:
            return float(score)
        return float(score) + self.dealt * (d1[0] - d0[0]) - self.taken * (d1[1] - d0[1])


# -- config options: env -> env ---------------------------------------------------------------
def install(env, part: Reward):
    """Install a reward into the MinigameEnv under ``env``."""
    return install_part(env, "set_reward", "reward", part)


def sparse(env):
    """``reward=sparse``: :class:`Sparse`."""
    return install(env, Sparse())


def distance(env, weight: float = 1.0):
    """``reward=distance``: :class:`Distance`."""
    return install(env, Distance(weight))


def diff(env, weight: float = 1.0, normaliser: float | None = None):
    """``reward=diff``: :class:`Diff` (``normaliser``: pixels per unit of reward; null: the diagonal)."""
    return install(env, Diff(weight, normaliser))


def combat(env, dealt: float = 10 / 145, taken: float = 1 / 45):
    """``reward=combat``: :class:`Combat` (per hit point dealt / taken)."""
    return install(env, Combat(dealt, taken))
