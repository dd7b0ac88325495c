"""benchmarks/dr_targeting.py's ``kite`` rule: its 800-action space and its step-back decision."""

import importlib
from pathlib import Path

import numpy as np
import pytest

from sc2hrl.engine import camera
from sc2hrl.engine.functions import SCREEN_FUNCTIONS
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def bench(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT / "benchmarks"))
    return importlib.import_module("dr_targeting")


def world_of(bench, seed=3):
    env = BatchedMinigameEnv("DefeatRoaches", 1, seed=seed, action_space=bench.KiteActions(20, 20))
    env.reset(seed=seed)
    return env


def test_kite_actions_are_the_attack_grid_then_the_same_cells_with_move(bench):
    env = world_of(bench)
    kite, grid = env.actions, GridActions(20, 20, function="Attack_screen").bind(env.actions.geometry)
    assert kite.n == 800 and kite.cells == 400
    for cell in (0, 37, 399):
        assert kite.function_of(cell) == SCREEN_FUNCTIONS["Attack_screen"]
        assert kite.function_of(400 + cell) == SCREEN_FUNCTIONS["Move_screen"]
        assert kite.target(cell, None) == kite.target(400 + cell, None) == grid.target(cell, None)
    assert kite.action_for(None, (30, 40)) == grid.action_for(None, (30, 40))


def test_kite_steps_back_away_from_the_roaches_while_the_weapons_cool_down(bench):
    env = world_of(bench)
    size = env.actions.geometry.size
    squad = np.array([[30.0, 28.0 + dy] for dy in (0, 1, -1, 2, -2)])
    line = np.array([[3.0, dy] for dy in (0.5, -0.5, 1.5, -1.5)])
    epos = squad.mean(axis=0) + line  # roaches 3 units right of the squad
    cooling = np.full(len(squad), 5.0)
    index = bench.kite(env.actions, epos, squad, cooling, 0)
    assert index >= env.actions.cells  # a Move_screen click
    px, py = env.actions.target(index, None)
    cx, cy = camera.world_to_screen(*squad.mean(axis=0), size)
    assert px < cx - 5 and abs(py - cy) <= 2  # left, away from the roaches
    wall = squad - [6.0, 0.0]  # x 24: 3 units back would leave the playable region (x >= 22.5)
    epos = wall.mean(axis=0) + line
    px, py = env.actions.target(bench.kite(env.actions, epos, wall, cooling, 0), None)
    cx, cy = camera.world_to_screen(*wall.mean(axis=0), size)
    assert abs(py - cy) > 5 and abs(px - cx) <= 2  # along the wall instead
    ready = np.zeros(len(squad))
    index = bench.kite(env.actions, epos, wall, ready, 2)
    ex, ey = camera.world_to_screen(*epos[2], size)
    assert index == env.actions.action_for(None, (ex, ey))  # ready: Attack_screen on roach 2's cell
    far = epos + 20.0  # no roach near: no reason to step back
    assert bench.kite(env.actions, far, wall, cooling, 1) < env.actions.cells


def test_kite_rule_plays_whole_episodes(bench):
    scores = bench.play("kite", 2, 20, step_mul=32)
    assert scores.shape == (2,) and np.isfinite(scores).all() and (scores >= -14).all()
