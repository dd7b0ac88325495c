"""Property test: random FunctionCalls either act or raise ValueError, and never break the world."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pysc2.lib import actions

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from sc2hrl.engine import camera, make_env, units

pytestmark = pytest.mark.sc2

ENVS = {}


def env_for(map_name):
    if map_name not in ENVS:
        ENVS[map_name] = make_env(map_name, screen_size=32, minimap_size=16, random_seed=0)
        ENVS[map_name].reset()
    return ENVS[map_name]


arg = st.lists(st.integers(-3, 70), min_size=0, max_size=3)
call = st.one_of(
    st.builds(lambda f, a: actions.FunctionCall(f, a),
              st.sampled_from([0, 1, 2, 3, 4, 5, 7, 12, 13, 274, 331, 332, 333, 334, 451, 452, 453]),
              st.lists(arg, min_size=0, max_size=3)),
    st.builds(lambda f, a: actions.FunctionCall(f, a), st.integers(-5, 600), st.lists(arg, max_size=3)),
)


def check_world(w):
    a = w.alive[0]
    assert (w.selected[0] <= a).all() and (w.groups[0] <= a[None]).all()
    x0, y0, x1, y1 = camera.PLAYABLE
    p = w.pos[0, a]
    assert ((p[:, 0] >= x0) & (p[:, 0] <= x1) & (p[:, 1] >= y0) & (p[:, 1] <= y1)).all()
    hp = w.hp[0, a & units.COMBATANT[w.kind[0]]]
    assert (hp > 0).all() and (hp <= units.HP_MAX.max()).all()
    assert np.isfinite(w.pos).all()


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(map_name=st.sampled_from(["MoveToBeacon", "CollectMineralShards", "DefeatRoaches"]),
       calls=st.lists(call, min_size=1, max_size=6))
def test_random_calls_act_or_raise_value_error(map_name, calls):
    env = env_for(map_name)
    for c in calls:
        loop = env.world.game_loop.copy()
        pos = env.world.pos.copy()
        try:
            ts = env.step([c])[0]
        except ValueError:
            np.testing.assert_array_equal(env.world.game_loop, loop)
            np.testing.assert_array_equal(env.world.pos, pos)
            continue
        check_world(env.world)
        obs = ts.observation
        assert obs.feature_screen.shape == (27, 32, 32)
        assert set(obs.available_actions) >= {0, 1, 2, 3, 4}
