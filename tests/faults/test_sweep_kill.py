"""A sweep process killed with ``kill -9`` mid-trial: run again, the study resumes; the trial in
flight, silent since its process died, is failed as stale (not spent) and redone."""

import os
import signal
import subprocess
import time

import pytest

from tests.sweeper.sweeper_helpers import app_command, load_study, run_app, states, sweep_env

pytestmark = pytest.mark.faults


def test_kill_9_of_a_sweep_mid_trial_then_rerun_finishes_the_study(tmp_path):
    sweep = tmp_path / "sweep"
    overrides = ["hydra.sweeper.n_trials=3", "hydra.sweeper.heartbeat_interval=1", "sleep=0.5"]
    proc = subprocess.Popen(app_command(sweep, *overrides), cwd=tmp_path, env=sweep_env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while not (sweep / "1" / "results" / "started").exists() and time.time() < deadline:
        time.sleep(0.05)  # trial 1 is in flight
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    study = load_study(f"sqlite:///{sweep / 'optuna.db'}")
    assert states(study)[1] == "RUNNING"  # what a dead process leaves
    time.sleep(2.5)  # > 2 heartbeat intervals: trial 1 is stale
    run_app(sweep, *overrides)
    study = load_study(f"sqlite:///{sweep / 'optuna.db'}")
    final = states(study)
    assert final[1] == "FAIL" and "fail_reason" not in study.trials[1].user_attrs  # interrupted, not spent
    assert list(final.values()).count("COMPLETE") == 3 and "RUNNING" not in final.values()
