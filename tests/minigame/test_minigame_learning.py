"""Learning checks of the compass agent on MoveToBeacon (seed 0, embedded engine).

The short one (8 training episodes, about 20-40 s on 2 cores) always runs; the full one (30
episodes and 20 greedy test episodes, about 80 s) is opt-in:
SC2HRL_LEARNING_TESTS=1 python -m pytest tests/minigame/test_minigame_learning.py
"""

from __future__ import annotations

import csv
import os

import pytest

# mean beacons per episode of uniform random compass actions on seeds 20000-20099
# (benchmarks/results/minigame_learning/notes.md)
RANDOM_COMPASS_M2B = 0.37


@pytest.mark.slow
def test_compass_preset_beats_random_within_8_episodes(run_train, tmp_path):
    run = tmp_path / "run"
    run_train("agent=compass", "env=move2beacon", "train.episodes=8", "eval.every_episodes=0",
              "train.progress=false", f"hydra.run.dir={run}", timeout=180)
    scores = [float(r["score"]) for r in csv.DictReader(open(run / "results" / "episodes.csv"))]
    # measured 8, 6, 15, 14 in episodes 5-8 (epsilon still 0.4-0.6); random: 0.37
    assert sum(scores[-4:]) / 4 >= 10 * RANDOM_COMPASS_M2B, scores


@pytest.mark.slow
@pytest.mark.skipif(os.environ.get("SC2HRL_LEARNING_TESTS") != "1",
                    reason="learning check: set SC2HRL_LEARNING_TESTS=1 (about 80 s)")
def test_compass_agent_nears_the_expert_on_move_to_beacon(run_train, tmp_path):
    run = tmp_path / "run"
    run_train("experiment=ablations/best_compass_m2b", "train.progress=false", f"hydra.run.dir={run}", timeout=400)
    rows = list(csv.DictReader(open(run / "results" / "train_evaluations.csv")))
    greedy = float(rows[-1]["mean_score"])  # 20 greedy test episodes after 30 training episodes
    assert greedy >= 18.0 > 40 * RANDOM_COMPASS_M2B, greedy  # the 8-direction expert: 24.9
