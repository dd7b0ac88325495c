"""benchmarks/sc2le_random_calls.py: random policies restricted to a family of pysc2 functions."""

import importlib
from pathlib import Path

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from sc2hrl.config.store import register_configs
from sc2hrl.wiring.envs import build_vector_env, interface_of

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def bench(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT / "benchmarks"))
    return importlib.import_module("sc2le_random_calls")


def env_of(worlds):
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("train", overrides=["experiment=sc2le", "env=move2beacon", f"env.num_envs={worlds}"])
    return build_vector_env(cfg)


def test_calls_that_never_move_the_marine_never_score_and_whole_episodes_are_counted(bench):
    env = env_of(3)
    interface = interface_of(env)
    rng = np.random.default_rng(0)
    for family in ("no_op", "selections (select_point, select_rect, select_army, select_control_group)"):
        got = bench.play(env, interface, np.asarray(bench.FAMILIES[family], np.int64), 4, rng)
        assert got.shape == (4,) and (got == 0).all()
    # the unrestricted random policy finds beacons (MoveToBeacon's random policy scores about 1 an episode)
    assert bench.play(env, interface, None, 6, rng).sum() > 0
    env.close()
