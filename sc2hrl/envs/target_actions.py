"""``TargetActions``: any of a few pysc2 functions at any playable pixel, as one Discrete space.

The hierarchical agent's env uses it: every option (a skill trained with its own compass or grid
actions, a scripted skill, a primitive compass move) ends as "function F at pixel (x, y)", and
this space can express all of them. Index ``f * P + (y - y_min) * W + (x - x_min)`` where ``P =
H * W`` is the number of playable pixels and ``f`` the position of F in ``functions``.

``unit_commands=true`` (``action_space.unit_commands``) doubles the space: the indices from
``F * P`` on are the same commands for one own unit alone, the units taking turns in the order of
their tags (what a skill trained with ``action_space.per_unit=true`` answers; the env selects the
unit in turn with pysc2's ``select_point`` first, and the whole army again with ``select_army``
before the next command to the army; ``sc2hrl.envs.minigame.MinigameEnv``). The env's infos then
also hold ``unit_xy`` (the pixel of the unit whose turn is next) and ``others_xy``.
"""

from __future__ import annotations

from collections.abc import Sequence

from sc2hrl.engine.functions import SCREEN_FUNCTIONS
from sc2hrl.envs.action_spaces import ActionSpace


class TargetActions(ActionSpace):
    """Every ``(function, playable pixel)`` pair (default functions: Move_screen, Attack_screen)."""

    needs_army = False  # an index is a fixed pixel

    def __init__(self, functions: Sequence[str] = ("Move_screen", "Attack_screen"), unit_commands: bool = False):
        functions = [str(f) for f in functions]
        if not functions:
            raise ValueError("action_space.functions must name at least one function")
        super().__init__(functions[0])
        for f in functions:
            if f not in SCREEN_FUNCTIONS:
                raise ValueError(f"action_space.functions: unknown {f!r}, choose from {sorted(SCREEN_FUNCTIONS)}")
        self.functions = functions
        self.function_ids = [SCREEN_FUNCTIONS[f] for f in functions]
        self.unit_commands = bool(unit_commands)

    @property
    def pixels(self) -> int:
        h, w = self.geometry.shape
        return h * w

    @property
    def army_n(self) -> int:
        """The commands to the whole army (the first indices)."""
        return len(self.functions) * self.pixels

    @property
    def n(self) -> int:
        return self.army_n * (2 if self.unit_commands else 1)

    def is_unit(self, index) -> bool:
        """Whether action ``index`` commands the unit in turn alone (``unit_commands``)."""
        return self.unit_commands and int(index) >= self.army_n

    def function_of(self, index):
        return self.function_ids[int(index) % self.army_n // self.pixels]

    def target(self, index, army_xy, enemy_xy=None, screen=None):
        x_min, y_min, _, _ = self.geometry.pixel_box
        r, c = divmod(int(index) % self.pixels, self.geometry.shape[1])
        return x_min + c, y_min + r

    def index_of(self, function_id: int, pixel, unit: bool = False) -> int:
        """The index of ``function_id`` at ``pixel`` (clamped into the playable area); ``unit``: for
        the unit in turn alone (``unit_commands`` only)."""
        if unit and not self.unit_commands:
            raise ValueError("a command to one unit needs action_space.unit_commands=true")
        if function_id not in self.function_ids:
            names = {v: k for k, v in SCREEN_FUNCTIONS.items()}
            raise ValueError(f"function {names.get(function_id, function_id)} is not among action_space.functions "
                             f"{self.functions}")
        x, y = self.geometry.clamp(*pixel)
        x_min, y_min, _, _ = self.geometry.pixel_box
        local = (y - y_min) * self.geometry.shape[1] + (x - x_min)
        return self.function_ids.index(function_id) * self.pixels + local + (self.army_n if unit else 0)

    def action_for(self, army_xy, goal_xy):
        return self.index_of(self.function_ids[0], goal_xy if goal_xy is not None else (army_xy or (0, 0)))

