"""``order``: the army's standing order, the cell where the last command was sent.

A click of ``Attack_screen`` on a roach focuses the squad's fire on it until the next click, and a grid
action space with ``noop=true`` lets the agent keep that order. But the feature screen does not show which
unit the order is on, so ``Q(s, no-op)`` cannot tell a good order from a bad one
(benchmarks/results/minigame_learning/notes.md, DefeatRoaches). This channel marks where the last command
was sent: the observation cell of the last action's target pixel, kept through no-ops, cleared by a reset.
It is the agent's own previous action, so it means the same on the embedded engine and on the real game
(an agent that feeds its last action back, as IMPALA and R2D2 do).

The mark is drawn exactly as a unit on that pixel would be: one pixel on the (S, S) screen, cropped
and resized by the env's own observation part. Only action spaces whose targets do not depend on
where the army stands (``needs_army`` false: the grid, the screen) have a fixed cell per index.
"""

from __future__ import annotations

import numpy as np

from sc2hrl.envs.channels.base import Channel, draw_pixel


class OrderChannel(Channel):
    """One 0/1 plane: the cell of the last command sent (cached per action index)."""

    def __init__(self, base, num_worlds: int):
        super().__init__(base, num_worlds)
        actions = base.actions
        if getattr(actions, "needs_army", True):
            raise ValueError(f"env.channels: order needs an action space with fixed targets (grid, screen), "
                             f"not {type(actions).__name__}: a compass target moves with the army")
        self._cache: dict[int, np.ndarray | None] = {}
        self.orders = np.zeros((self.num_worlds, *self.shape), np.uint8)

    def mark(self, index: int) -> np.ndarray | None:
        """The mark of action ``index``'s target pixel (None: a no-op, which keeps the order)."""
        index = int(index)
        if index not in self._cache:
            pixel = self.base.actions.target(index, None)
            self._cache[index] = None if pixel is None else draw_pixel(self.base.observation, pixel)
        return self._cache[index]

    def reset(self, w):
        self.orders[w] = 0

    def before_step(self, w, action):
        mark = self.mark(action)
        if mark is not None:  # a no-op keeps the standing order, and its mark
            self.orders[w] = mark

    def draw(self, w, info):
        return self.orders[w][None]
