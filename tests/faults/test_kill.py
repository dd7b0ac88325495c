"""``kill -9`` at random moments of a toy run (checkpoint writes included), each followed by a
resume: nothing unloadable, no temporary file left, no row duplicated or missing, and with
``train.save_replay=true`` the resumed run's rows equal an uninterrupted run's."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from sc2hrl.runs import checkpoints as ckpt
from tests.conftest import ROOT, run_entry

pytestmark = pytest.mark.faults

RUN = ["train.episodes=40", "agent.learning_starts=50", "agent.batch_size=16", "replay.capacity=5000",
       "train.model_save_period=1", "train.save_replay=true", "train.progress=false", "seed=5"]
COLUMNS = ("episode", "step", "return", "length", "epsilon", "loss", "mean_q", "score")  # all but wall_time


def rows(run):
    import csv

    with open(run / "results" / "episodes.csv", newline="") as f:
        return [tuple(r[c] for c in COLUMNS) for r in csv.DictReader(f)]


def kill_at(run, delay: float) -> bool | None:
    """Start the run (fresh or resumed), kill -9 it after ``delay`` s; True if it was still running,
    None if it had finished the whole run by then (exit 0)."""
    args = [f"resume={run}"] if (run / "checkpoints" / "latest.pt").exists() else [f"hydra.run.dir={run}"]
    proc = subprocess.Popen([sys.executable, str(ROOT / "train.py"), *RUN, *args], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(delay)
    alive = proc.poll() is None
    if alive:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=60)
    return True if alive else (None if proc.returncode == 0 else False)


def test_kill_9_then_resume_loses_nothing_and_matches_an_uninterrupted_run(tmp_path):
    reference = tmp_path / "reference"
    run_entry("train.py", *RUN, f"hydra.run.dir={reference}")
    run = tmp_path / "killed"
    rng = np.random.default_rng(0)
    kills, finished = 0, False
    for delay in rng.uniform(2.5, 4.5, size=3):  # interpreter start ~2 s, then episodes and checkpoints
        killed = kill_at(run, float(delay))
        if (run / "checkpoints" / "latest.pt").exists():
            ckpt.load(run / "checkpoints" / "latest.pt")  # loadable after every kill
        if killed is None:  # a fast machine: the run (or its resume) finished before the kill
            finished = True
            break
        kills += killed
    if not finished:
        fresh = not (run / "checkpoints" / "latest.pt").exists()
        run_entry("train.py", *RUN, f"hydra.run.dir={run}" if fresh else f"resume={run}")
    assert kills >= 1
    assert not list(run.rglob("*.tmp"))
    got, want = rows(run), rows(reference)
    assert [r[0] for r in got] == [str(i) for i in range(1, 41)]  # none duplicated, none missing
    assert got == want


def test_kill_9_of_distill_then_rerun_continues_to_the_same_student(tmp_path, skill_runs):
    import torch

    args = [f"skills=[{skill_runs['beacon']}]", "distill.states_per_teacher=300", "distill.agreement_states=50",
            "distill.steps=200", "distill.save_every=10", "distill.batch_size=32", "distill.test_episodes=1",
            "progress=false"]
    reference = tmp_path / "reference"
    run_entry("distill.py", *args, f"hydra.run.dir={reference}")
    run = tmp_path / "killed"
    student = run / "checkpoints" / "student.pt"
    proc = subprocess.Popen([sys.executable, str(ROOT / "distill.py"), *args, f"hydra.run.dir={run}"], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while not student.exists() and proc.poll() is None and time.time() < deadline:
        time.sleep(0.02)  # until the first checkpoint of the student in training
    time.sleep(0.3)  # a few more steps (and maybe a checkpoint write) before the kill
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    cut = ckpt.load(student)
    assert cut["training"] is not None and 0 < cut["training"]["step"] < 200
    run_entry("distill.py", *args, f"hydra.run.dir={run}")  # the same command again: it continues
    got, want = ckpt.load(student), ckpt.load(reference / "checkpoints" / "student.pt")
    assert got["training"] is None and got["heads"] == want["heads"]
    assert all(torch.equal(got["network"][k], want["network"][k]) for k in want["network"])
    assert not list(run.rglob("*.tmp"))
