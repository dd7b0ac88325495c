"""Opt-in learning check (about 70-100 s on 2 cores): SC2HRL_LEARNING_TESTS=1 python -m pytest tests/minigame."""

from __future__ import annotations

import csv
import os

import pytest

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(os.environ.get("SC2HRL_LEARNING_TESTS") != "1",
                                 reason="learning check: set SC2HRL_LEARNING_TESTS=1 (about 90 s)")]

RANDOM_COMPASS_M2B = 0.15  # mean beacons of uniform random compass actions, 20 episodes, same seeds


def test_compass_agent_beats_random_on_move_to_beacon(run_train, tmp_path):
    run = tmp_path / "run"
    run_train("experiment=best_compass_m2b", "train.progress=false", f"hydra.run.dir={run}", timeout=300)
    rows = list(csv.DictReader(open(run / "results" / "train_evaluations.csv")))
    greedy = float(rows[-1]["mean_score"])  # 20 greedy test episodes after 30 training episodes
    assert greedy >= 1.0 > 5 * RANDOM_COMPASS_M2B, greedy  # measured 3.2 with seed 0
