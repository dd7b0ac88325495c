"""sc2hrl.envs.vector.SyncVectorEnv steps as gymnasium's SyncVectorEnv does, faster only."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

from sc2hrl.envs.vector import SyncVectorEnv


class InfoEnv(gym.Wrapper):
    """CartPole whose info carries the step count on every third step (infos of some envs only)."""

    def __init__(self):
        super().__init__(gym.make("CartPole-v1"))
        self.t = 0

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.t += 1
        return obs, reward, terminated, truncated, ({"t": self.t} if self.t % 3 == 0 else info)


def trace(venv, steps=400, seed=0):
    rng = np.random.default_rng(seed)
    out = [venv.reset(seed=5)]
    for _ in range(steps):
        step = venv.step(rng.integers(2, size=venv.num_envs))
        out.append(step)
        done = np.logical_or(step[2], step[3])
        if done.any():
            out.append(venv.reset(options={"reset_mask": done}))
    return out


def same(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)) or (isinstance(a, np.ndarray) and a.dtype == object):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if a is None or b is None:
        return a is b
    return np.array_equal(np.asarray(a), np.asarray(b)) and np.asarray(a).dtype == np.asarray(b).dtype


@pytest.mark.parametrize("make", [lambda: gym.make("CartPole-v1"), InfoEnv])
@pytest.mark.parametrize("n", [1, 3])
def test_lean_step_is_gymnasiums_step(make, n):
    ours = SyncVectorEnv([make for _ in range(n)], autoreset_mode=AutoresetMode.DISABLED)
    theirs = gym.vector.SyncVectorEnv([make for _ in range(n)], autoreset_mode=AutoresetMode.DISABLED)
    assert ours._lean
    a, b = trace(ours), trace(theirs)
    assert len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    assert any("t" in step[-1] for step in a[1:]) == (make is InfoEnv)  # infos of some envs were merged


def test_lean_step_returns_copies_and_keeps_gymnasiums_checks():
    venv = SyncVectorEnv([lambda: gym.make("CartPole-v1")], autoreset_mode=AutoresetMode.DISABLED)
    first, _ = venv.reset(seed=0)
    obs, *_ = venv.step(np.array([1]))
    again, *_ = venv.step(np.array([1]))
    assert not np.shares_memory(obs, again) and not np.array_equal(obs, again)
    while True:  # step to the end, then once more without a reset: gymnasium's assertion
        *_, terminated, truncated, _ = venv.step(np.array([1]))
        if terminated[0] or truncated[0]:
            break
    with pytest.raises(AssertionError):
        venv.step(np.array([1]))


def test_other_modes_and_spaces_take_gymnasiums_step():
    same_step = SyncVectorEnv([lambda: gym.make("CartPole-v1")], autoreset_mode=AutoresetMode.SAME_STEP)
    assert not same_step._lean
    a = trace(same_step, 100)
    b = trace(gym.vector.SyncVectorEnv([lambda: gym.make("CartPole-v1")], autoreset_mode=AutoresetMode.SAME_STEP), 100)
    assert all(same(x, y) for x, y in zip(a, b))
    blackjack = SyncVectorEnv([lambda: gym.make("Blackjack-v1")], autoreset_mode=AutoresetMode.DISABLED)
    assert not blackjack._lean  # a Tuple observation


def test_subprocess_envs_give_the_same_training_run_as_in_process_ones(tmp_path):
    """env.vector=async (one façade per subprocess, what the real game needs) against the in-process
    vector env: the same seeds, the same episodes."""
    import csv

    from tests.conftest import run_entry

    got = {}
    for kind in ("sync", "async"):
        run = tmp_path / kind
        run_entry("train.py", "agent=compass", "env=move2beacon", "env.num_envs=2", f"env.vector={kind}",
                  "train.episodes=4", "train.progress=false", f"hydra.run.dir={run}")
        with open(run / "results" / "episodes.csv", newline="") as f:
            got[kind] = [{k: v for k, v in r.items() if k != "wall_time"} for r in csv.DictReader(f)]
    assert len(got["sync"]) == 4 and got["sync"] == got["async"]
