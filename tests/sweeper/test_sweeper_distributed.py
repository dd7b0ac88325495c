"""Trials in parallel: a process launcher, and several sweep processes sharing one study."""

import os
import subprocess
import uuid

import optuna
import pytest
from sweeper_helpers import app_command, load_study, run_app, states, sweep_env

POSTGRES = os.environ.get("SC2HRL_TEST_POSTGRES_URL")


def test_joblib_launcher_runs_a_batch_in_worker_processes_with_pruning(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher", reason="pip install hydra-joblib-launcher")
    sweep = tmp_path / "sweep"
    run_app(sweep, "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "hydra.sweeper.n_jobs=2",
            "hydra/sweeper/pruner=median", "hydra.sweeper.pruner.n_startup_trials=1", "bad_on=[2,3]")
    study = load_study(f"sqlite:///{sweep / 'optuna.db'}")
    assert states(study) == {0: "COMPLETE", 1: "COMPLETE", 2: "PRUNED", 3: "PRUNED"}
    pids = {(sweep / str(n) / "results" / "done.txt").read_text().split("pid=")[1] for n in range(4)}
    assert str(os.getpid()) not in pids and len(pids) >= 1  # the trials ran outside the sweeper



@pytest.mark.parametrize("kind", ["sqlite", "journal", "postgres"])
def test_two_sweep_processes_share_one_study_without_duplicates(tmp_path, kind):
    storage = {
        "sqlite": f"sqlite:///{tmp_path / 'shared.db'}",
        "journal": f"journal:{tmp_path / 'shared.log'}",
        "postgres": POSTGRES,
    }[kind]
    if storage is None:
        pytest.skip("set SC2HRL_TEST_POSTGRES_URL to a PostgreSQL database URL")
    name = f"shared_{uuid.uuid4().hex[:8]}"
    overrides = [f"hydra.sweeper.storage={storage}", f"hydra.sweeper.study_name={name}",
                 "hydra.sweeper.n_trials=6", "sleep=0.25", "steps=2"]
    procs = [
        subprocess.Popen(app_command(tmp_path / f"worker{i}", *overrides), cwd=tmp_path, env=sweep_env(),
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        for i in range(2)
    ]
    outs = [p.communicate(timeout=180)[0] for p in procs]
    assert [p.returncode for p in procs] == [0, 0], outs
    if kind == "journal":
        backend = optuna.storages.journal.JournalFileBackend(str(tmp_path / "shared.log"))
        storage = optuna.storages.JournalStorage(backend)
    study = load_study(storage, name)
    complete = [t for t in study.trials if t.state.name == "COMPLETE"]
    assert len(complete) == 6
    others = [t for t in study.trials if t.state.name != "COMPLETE"]
    assert all(t.user_attrs.get("discarded", "").startswith("surplus") for t in others)
    ran = [int(d.name) for w in ("worker0", "worker1") for d in (tmp_path / w).iterdir() if d.name.isdigit()]
    assert sorted(ran) == sorted(t.number for t in complete)  # every trial ran once, in one process
    assert all(any(d.name.isdigit() for d in (tmp_path / w).iterdir()) for w in ("worker0", "worker1"))
    assert len({tuple(t.params.values()) for t in complete}) == 6  # no two processes drew alike


def test_journal_storage_path_is_relative_to_the_launch_directory(tmp_path):
    run_app(tmp_path / "sweep", "hydra.sweeper.storage=journal:study.log", "hydra.sweeper.n_trials=2")
    backend = optuna.storages.journal.JournalFileBackend(str(tmp_path / "study.log"))
    study = load_study(optuna.storages.JournalStorage(backend))
    assert states(study) == {0: "COMPLETE", 1: "COMPLETE"}


@pytest.mark.parametrize("kind", ["sqlite", "postgres"])
def test_submitit_local_launcher_runs_two_parallel_trials_on_one_storage(tmp_path, kind):
    """hydra/launcher=submitit_local: the code path of a SLURM sweep (submitit jobs), two trials
    at a time, each job reporting to the study in the shared storage by itself."""
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher", reason="pip install hydra-submitit-launcher")
    storage = {"sqlite": f"sqlite:///{tmp_path / 'shared.db'}", "postgres": POSTGRES}[kind]
    if storage is None:
        pytest.skip("set SC2HRL_TEST_POSTGRES_URL to a PostgreSQL database URL")
    name = f"submitit_{uuid.uuid4().hex[:8]}"
    sweep = tmp_path / "sweep"
    run_app(sweep, "hydra/launcher=submitit_local", "hydra.launcher.timeout_min=5", "hydra.launcher.cpus_per_task=1",
            "hydra.sweeper.n_jobs=2", "hydra.sweeper.n_trials=4", f"hydra.sweeper.storage={storage}",
            f"hydra.sweeper.study_name={name}", "sleep=0.2", "steps=2", timeout=300)
    study = load_study(storage, name)
    assert sorted(states(study).values()) == ["COMPLETE"] * 4
    pids = {(sweep / str(n) / "results" / "done.txt").read_text().split("pid=")[1] for n in range(4)}
    assert str(os.getpid()) not in pids and len(pids) == 4  # each trial a submitit job of its own
