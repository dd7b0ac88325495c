"""The compiled game loop (sc2hrl.engine.kernel) leaves the numpy loop's state, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from sc2hrl.engine import camera, mechanics, units
from sc2hrl.engine.core import (
    ATTACK_UNIT,
    CMD_ATTACK,
    CMD_HOLD,
    CMD_MOVE,
    CMD_SELECT_ARMY,
    CMD_STOP,
    HOLD,
    PATROL,
    BatchedWorld,
)
from sc2hrl.engine.kernel import AVAILABLE
from sc2hrl.engine.maps import MAPS

pytestmark = pytest.mark.skipif(not AVAILABLE, reason="numba is not installed")

STATE = ("alive", "kind", "alliance", "pos", "hp", "cd", "tag", "selected", "okind", "opos", "otgt", "otag",
         "ppos", "atgt", "atag", "died", "damage", "game_loop", "score", "done")


@pytest.fixture
def restore_kernel():
    yield
    mechanics.set_kernel("auto")


def _commands(rng, world):
    """Random commands, a third of the attacks clicked on a unit's pixel, plus queued patrols,
    hold positions and attacks on units issued straight to the world, and jolts: a unit moved by
    up to 6 (its auto-target beyond the leash) or onto another unit (coincident units separate)."""
    n, s = world.n_worlds, world.screen_size
    cmds = np.zeros((n, 3), np.int64)
    cmds[:, 0] = rng.choice([0, CMD_MOVE, CMD_ATTACK, CMD_ATTACK, CMD_SELECT_ARMY, CMD_STOP, CMD_HOLD], n)
    cmds[:, 1:] = rng.integers(0, s, (n, 2))
    for w in range(n):
        alive = np.nonzero(world.alive[w] & (world.alliance[w] != units.NEUTRAL))[0]
        if cmds[w, 0] == CMD_ATTACK and alive.size and rng.random() < 0.33:
            x, y = world.pos[w, rng.choice(alive)]
            cmds[w, 1:] = camera.world_to_screen_px(x, y, s)
        if alive.size >= 2 and rng.random() < 0.1:
            a, b = rng.choice(alive, 2, replace=False)
            world.pos[w, a] = world.pos[w, b] if rng.random() < 0.3 else world.pos[w, a] + rng.uniform(-6, 6, 2)
        own = world.own_army()[w]
        if own.any() and rng.random() < 0.15:
            mask = own & (rng.random(own.shape) < 0.5)
            kind = rng.choice([PATROL, HOLD, ATTACK_UNIT])
            target = int(rng.choice(alive)) if kind == ATTACK_UNIT and alive.size else -1
            if kind != ATTACK_UNIT or target >= 0:
                world.issue(w, mask, kind, tuple(rng.uniform([22, 20], [44, 36])), target, queued=rng.random() < 0.5)
    return cmds


@pytest.mark.parametrize("map_name", sorted(MAPS))
def test_the_compiled_loop_leaves_the_numpy_loops_state(map_name, restore_kernel):
    worlds = {k: BatchedWorld(map_name, 5, seed=3, auto_select=True) for k in ("numpy", "numba")}
    rngs = {k: np.random.default_rng(7) for k in worlds}
    for step in range(160):
        out = {}
        for k, world in worlds.items():
            mechanics.set_kernel(k)
            out[k] = world.step(_commands(rngs[k], world))
        for name in STATE:
            a, b = getattr(worlds["numpy"], name), getattr(worlds["numba"], name)
            assert np.array_equal(a, b), f"{map_name}, step {step}: {name} differs"
        for x, y in zip(out["numpy"], out["numba"]):
            assert np.array_equal(x, y)
    fought = worlds["numba"].damage.sum() > 0 if worlds["numba"].map.has_combat else True
    assert fought  # the comparison covered combat where the map has it


def test_engine_kernel_names_are_checked(restore_kernel):
    with pytest.raises(ValueError, match="engine_kernel"):
        mechanics.set_kernel("fortran")
    assert mechanics.set_kernel("numpy") == "numpy"
    assert mechanics.current_kernel() == "numpy"
    assert mechanics.set_kernel("auto") == "numba"
