"""benchmarks/dr_memory.py: KiteExpert's click with quantised hit points and its three tie-breaks."""

import importlib
from pathlib import Path

import numpy as np
import pytest

from sc2hrl.agents.minigame_experts import KiteExpert

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def bench(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT / "benchmarks"))
    return importlib.import_module("dr_memory")


def units():
    marines = [[1, 10, 30, 45, 0]] * 3
    roaches = [[4, 20, 30, 140, 0], [4, 22, 36, 135, 0], [4, 50, 50, 131, 0]]  # ratios .97, .93, .90
    return np.array(marines + roaches, float)


def test_exact_hit_points_pick_the_weakest_and_levels_tie_them(bench):
    rng, weakest = np.random.default_rng(0), KiteExpert(target="weakest")
    assert list(bench.click(units(), weakest, 0, "first", None, rng)) == [50, 50]
    # in 4 levels all three read 4 (round(3.6..3.9)): the first slot, or the one nearest the last target
    assert list(bench.click(units(), weakest, 4, "first", None, rng)) == [20, 30]
    assert list(bench.click(units(), weakest, 4, "last target", np.array([23.0, 37.0]), rng)) == [22, 36]
    assert list(bench.click(units(), weakest, 4, "last target", None, rng)) == [20, 30]  # no memory yet
    drawn = {tuple(bench.click(units(), weakest, 4, "random", None, rng)) for _ in range(60)}
    assert drawn == {(20, 30), (22, 36), (50, 50)}
    # 16 levels read 15, 15 and 14: the last is the weakest again
    assert list(bench.click(units(), weakest, 16, "random", None, rng)) == [50, 50]


def test_kill_time_divides_by_the_marines_in_range(bench):
    rng = np.random.default_rng(0)
    # the two near roaches have 3 marines within 5.9 world units (3.8 and 5.0 units away), the far one none
    assert list(bench.click(units(), KiteExpert(), 0, "first", None, rng)) == [22, 36]
    assert list(bench.click(units(), KiteExpert(), 4, "last target", np.array([20.0, 30.0]), rng)) == [20, 30]


def test_a_tiny_run_scores_every_world(bench):
    scores = bench.play(2, "weakest", 4, "last target")
    assert scores.shape == (2,) and np.isfinite(scores).all()
