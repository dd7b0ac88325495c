"""End-to-end sweeps of the tiny app: results, resume, pruning, failures, Ctrl-C."""

import signal
import subprocess
import time

import pytest
import yaml
from sweeper_helpers import app_command, load_study, run_app, states, sweep_env


def sqlite(path) -> str:
    return f"sqlite:///{path / 'optuna.db'}"


def test_sweep_writes_study_and_results(tmp_path):
    sweep = tmp_path / "sweep"
    run_app(sweep, "hydra.sweeper.plots=true")  # TensorBoard HParams: test_sweeper_train.py
    study = load_study(sqlite(sweep))
    assert states(study) == {n: "COMPLETE" for n in range(4)}
    for t in study.trials:  # each trial ran with its own sampled parameters in its own run dir
        assert (sweep / str(t.number) / "results" / "done.txt").read_text().startswith(f"{t.number} ")
        cfg = yaml.safe_load((sweep / str(t.number) / ".hydra" / "config.yaml").read_text())
        assert cfg["x"] == t.params["x"] and cfg["y"] == t.params["y"]
        assert 0 <= t.params["x"] <= 1 and 0.1 <= t.params["y"] <= 10
    results = yaml.safe_load((sweep / "optimization_results.yaml").read_text())
    assert results["best_value"] == study.best_value and results["best_params"] == study.best_params
    assert len((sweep / "trials.csv").read_text().splitlines()) == 5
    assert {p.name for p in (sweep / "plots").iterdir()} == {
        "optimization_history.png", "param_importances.png", "contour.png"}


def test_rerun_resumes_with_missing_trials_only(tmp_path):
    sweep = tmp_path / "sweep"
    run_app(sweep, "hydra.sweeper.n_trials=2")
    first = {t.number: t.params for t in load_study(sqlite(sweep)).trials}
    run_app(sweep, "hydra.sweeper.n_trials=5")
    study = load_study(sqlite(sweep))
    assert states(study) == {n: "COMPLETE" for n in range(5)}
    assert {n: study.trials[n].params for n in first} == first
    new = [tuple(t.params.values()) for t in study.trials]
    assert len(set(new)) == 5  # the joining process does not repeat the creator's random draws


def test_pruned_trial_is_recorded_and_its_run_dir_complete(tmp_path):
    sweep = tmp_path / "sweep"
    run_app(sweep, "hydra.sweeper.n_trials=2", "hydra/sweeper/pruner=median",
            "hydra.sweeper.pruner.n_startup_trials=1", "bad_on=[1]")
    study = load_study(sqlite(sweep))
    assert states(study) == {0: "COMPLETE", 1: "PRUNED"}
    assert study.trials[1].intermediate_values == {1: study.trials[1].value}  # stopped at step 1
    assert "pruned=True" in (sweep / "1" / "results" / "done.txt").read_text()


def test_failing_trials_do_not_stop_the_sweep(tmp_path):
    sweep = tmp_path / "sweep"
    proc = run_app(sweep, "fail_on=[1]", "nan_on=[2]")
    study = load_study(sqlite(sweep))
    assert states(study) == {0: "COMPLETE", 1: "FAIL", 2: "FAIL", 3: "COMPLETE"}
    assert "RuntimeError: trial 1 fails on purpose" in study.trials[1].user_attrs["fail_reason"]
    assert "nan" in study.trials[2].user_attrs["fail_reason"]
    assert "Trial 1 failed" in proc.stderr + proc.stdout
    run_app(sweep, "fail_on=[1]", "nan_on=[2]")  # failed trials are spent: the same sweep again does not redo them
    assert len(load_study(sqlite(sweep)).trials) == 4


def test_ctrl_c_keeps_finished_trials_and_rerun_redoes_the_interrupted(tmp_path):
    sweep = tmp_path / "sweep"
    cmd = app_command(sweep, "hydra.sweeper.n_trials=3", "sleep=0.5")
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=sweep_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 60
    while not (sweep / "1" / "results" / "started").exists() and time.time() < deadline:
        time.sleep(0.05)  # until trial 1 is inside its polite-stop handler
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 130, out
    study = load_study(sqlite(sweep))
    assert states(study) == {0: "COMPLETE", 1: "FAIL"}
    assert study.trials[1].user_attrs["discarded"].startswith("interrupted")
    assert (sweep / "1" / ".discarded").exists()  # the aggregation leaves its directory out
    assert "stopped=True" in (sweep / "1" / "results" / "done.txt").read_text()  # ended politely
    assert (sweep / "optimization_results.yaml").exists()
    run_app(sweep, "hydra.sweeper.n_trials=3", "sleep=0.5")  # the same sweep again
    assert [s for s in states(load_study(sqlite(sweep))).values()].count("COMPLETE") == 3


@pytest.mark.parametrize("sampler,pruner", [("cmaes", "hyperband"), ("random", "successive_halving")])
def test_every_sampler_and_pruner_option_runs(tmp_path, sampler, pruner):
    if sampler == "cmaes":
        pytest.importorskip("cmaes", reason="Optuna's CMA-ES sampler needs pip install cmaes")
    sweep = tmp_path / "sweep"
    run_app(sweep, f"hydra/sweeper/sampler={sampler}", f"hydra/sweeper/pruner={pruner}", "hydra.sweeper.n_trials=3")
    study = load_study(sqlite(sweep))
    assert set(states(study).values()) <= {"COMPLETE", "PRUNED"} and len(study.trials) == 3
    assert study.user_attrs["sc2hrl:pruner"]["_target_"].lower().endswith(pruner.replace("_", "") + "pruner")


def test_in_memory_storage_with_the_basic_launcher(tmp_path):
    sweep = tmp_path / "sweep"
    run_app(sweep, "hydra.sweeper.storage=inmemory", "hydra.sweeper.n_trials=3", "hydra/sweeper/pruner=median",
            "hydra.sweeper.pruner.n_startup_trials=1", "bad_on=[1,2]")
    results = yaml.safe_load((sweep / "optimization_results.yaml").read_text())
    assert results["n_trials"] == {"COMPLETE": 1, "PRUNED": 2} and results["storage"].startswith("inmemory:")
    assert not (sweep / "optuna.db").exists()


def test_a_sweep_joining_a_study_of_another_sweep_is_refused_naming_the_difference(tmp_path):
    sweep = tmp_path / "sweep"
    run_app(sweep, "hydra.sweeper.n_trials=1")
    proc = run_app(sweep, "hydra.sweeper.n_trials=2", "sleep=0.01", check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert "created by another sweep" in proc.stderr and "sleep=0.01" in proc.stderr
    assert len(load_study(sqlite(sweep)).trials) == 1  # nothing of the second sweep ran


@pytest.mark.parametrize("overrides,words", [
    (["hydra.sweeper.n_trials=-3"], "n_trials"),
    (["hydra.sweeper.n_jobs=0"], "n_jobs"),
    (["x=tag(log, interval(1e-2, 1e-5))"], "x=tag(log, interval(1e-2, 1e-5))"),
    (["x=tag(log, interval(0, 1))"], "low > 0"),
])
def test_a_sweep_that_cannot_start_says_why_in_one_line_and_runs_nothing(tmp_path, overrides, words):
    sweep = tmp_path / "sweep"
    proc = run_app(sweep, *overrides, check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert proc.stderr.strip().startswith("error: ") and words in proc.stderr
    assert not (sweep / "0").exists()
