"""The batched-core vector env (env.batched=true)."""

import numpy as np

from sc2hrl.envs.action_spaces import CompassActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.runs import checkpoints as ckpt
from tests.conftest import TINY, run_entry


def make(n=4, seed=0, loops=80):
    return BatchedMinigameEnv("MoveToBeacon", n, game_steps_per_episode=loops, action_space=CompassActions(8.0),
                              seed=seed)


def test_steps_truncate_at_the_time_limit_and_reset_by_mask():
    env = make()
    obs, info = env.reset(seed=0)
    assert obs.shape == (4, 1, 64, 64) and obs.dtype == np.uint8 and env.observation_space.contains(obs)
    assert set(np.unique(obs)) <= {0, 1, 3}  # empty, own marine, the neutral beacon
    for t in range(10):  # 80 loops / step_mul 8
        obs, rewards, terminated, truncated, info = env.step(np.full(4, 1))
        assert not terminated.any() and (truncated.all() == (t == 9))
        assert set(info) == {"score"} and (info["score"] >= 0).all()
    mask = np.array([True, False, True, False])
    before = obs.copy()
    obs, _ = env.reset(options={"reset_mask": mask})
    assert np.array_equal(obs[~mask], before[~mask])  # untouched worlds keep their screens


def test_compass_moves_the_marine_right():
    env = make(n=2, loops=400)
    env.reset(seed=3)
    x0 = [env._scenes[w]["army_xy"][0] for w in range(2)]
    for _ in range(3):
        env.step(np.full(2, 1))  # right
    x1 = [env._scenes[w]["army_xy"][0] for w in range(2)]
    assert all(b > a + 3 for a, b in zip(x0, x1) if a < 50)


def test_same_seed_same_worlds():
    a, b = make(seed=5), make(seed=5)
    oa, _ = a.reset(seed=5)
    ob_, _ = b.reset(seed=5)
    assert np.array_equal(oa, ob_)
    rng = np.random.default_rng(0)
    for _ in range(5):
        act = rng.integers(4, size=4)
        assert np.array_equal(a.step(act)[0], b.step(act)[0])


def test_train_py_on_the_batched_core(tmp_path):
    run = tmp_path / "run"
    run_entry("train.py", "agent=compass", "env=move2beacon", *TINY, "env.num_envs=4", "env.batched=true",
              "env.game_steps_per_episode=160", f"hydra.run.dir={run}")
    state = ckpt.load(run / "checkpoints" / "latest.pt")
    assert state["agent"]["episodes"] == 8 and state["agent"]["policy"]["updates"] > 0
    assert state["agent"]["steps"] == 8 * 20  # 4 worlds x 20 steps x 2 rounds
