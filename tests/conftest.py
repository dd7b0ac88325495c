"""Shared helpers: run the entry points in child processes into tmp_path (``tests/forked.py``)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest
import torch

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from tests.forked import run_script

# In-process tests use one torch thread, like the entry points' default (num_threads=1): on a
# busy 2-core machine a second OpenMP thread makes small ops (softmax, log_softmax) 30x slower.
torch.set_num_threads(1)

ROOT = Path(__file__).resolve().parents[1]

# Tiny budgets that still optimise: learning starts after 50 steps, well inside 8 episodes.
TINY = ["train.episodes=8", "agent.learning_starts=50", "agent.batch_size=16", "train.model_save_period=4",
        "replay.capacity=2000", "train.progress=false"]


def run_entry(script: str, *overrides: str, check: bool = True, timeout: int = 240,
              env: dict | None = None) -> subprocess.CompletedProcess:
    """Run ``python <script> <overrides>`` from the repo root; fail with its output if it fails."""
    full_env = {**os.environ, "HYDRA_FULL_ERROR": "0", **(env or {})}
    proc = run_script([str(ROOT / script), *overrides], ROOT, full_env, timeout)  # tests/forked.py
    if check and proc.returncode != 0:
        pytest.fail(f"{script} {' '.join(overrides)} exited {proc.returncode}\n{proc.stdout}\n{proc.stderr}")
    return proc


@pytest.fixture
def tiny_run(tmp_path) -> Path:
    """A finished tiny CartPole training run directory."""
    run = tmp_path / "run"
    run_entry("train.py", *TINY, "eval.every_episodes=4", "eval.episodes=2", f"hydra.run.dir={run}")
    return run


# Tiny skill runs for the hierarchical agent: 2 short episodes each (50 agent steps), so that
# learning starts and a checkpoint exists; they are loaded as skills, not judged.
SKILL_TINY = ["train.episodes=2", "env.game_steps_per_episode=400", "agent.learning_starts=40",
              "agent.batch_size=16", "replay.capacity=500", "train.progress=false", "eval.every_episodes=0"]


@pytest.fixture(scope="session")
def skill_runs(tmp_path_factory) -> dict[str, Path]:
    """Tiny ``experiment=ablations/skill_beacon`` and ``skill_roaches`` runs and a student distilled from them."""
    root = tmp_path_factory.mktemp("skills")
    runs = {}
    for name in ("beacon", "roaches"):
        runs[name] = root / name
        run_entry("train.py", f"experiment=ablations/skill_{name}", *SKILL_TINY, f"hydra.run.dir={runs[name]}")
    runs["student"] = root / "student"
    run_entry("distill.py", f"skills=[{runs['beacon']},{runs['roaches']}]", *DISTILL_TINY,
              f"hydra.run.dir={runs['student']}")
    return runs


DISTILL_TINY = ["distill.states_per_teacher=200", "distill.agreement_states=100", "distill.steps=40",
                "distill.test_episodes=1", "progress=false"]
