"""A short CartPole training must beat a random policy clearly (greedy test episodes)."""

import csv

import gymnasium as gym
import numpy as np
import pytest

import sc2hrl.envs  # noqa: F401
from tests.conftest import run_entry


def random_policy_mean(episodes=50, seed=12345):
    env = gym.make("sc2hrl/ToyCartPole-v0")
    env.action_space.seed(seed)
    totals = []
    for i in range(episodes):
        env.reset(seed=seed + i)
        total, done = 0.0, False
        while not done:
            _, r, term, trunc, _ = env.step(env.action_space.sample())
            total, done = total + r, term or trunc
        totals.append(total)
    return float(np.mean(totals))


@pytest.mark.slow
def test_dqn_beats_random_on_cartpole(tmp_path):
    run = tmp_path / "run"
    run_entry("train.py", "seed=0", "train.episodes=10000", "train.max_steps=6000", "agent.learning_starts=500",
              "schedule.decay=2000", "schedule.end=0.02", "optim.lr=1e-3", "agent.target_update_unit=steps",
              "agent.target_update_period=200", "agent.batch_size=64", "train.progress=false",
              f"hydra.run.dir={run}")
    run_entry("evaluate.py", f"run={run}", "episodes=20", "seed=12345", f"hydra.run.dir={tmp_path / 'eval'}")
    with open(run / "results" / "evaluations.csv", newline="") as f:
        trained = np.mean([float(r["return"]) for r in csv.DictReader(f)])
    random_mean = random_policy_mean()
    assert random_mean < 40  # sanity: random play drops the pole within a few dozen steps
    assert trained >= 3 * random_mean, (trained, random_mean)
