"""Signals and hostile input at the edges: each defect reproduced by its command, and kept fixed."""

import csv
import signal
import subprocess
import sys
import time

import pytest

from tests.conftest import ROOT

pytestmark = pytest.mark.faults


def rows(path):
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def start(script, *overrides):
    return subprocess.Popen([sys.executable, str(ROOT / script), *overrides], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def wait_for(condition, timeout=90.0):
    deadline = time.time() + timeout
    while not condition():
        if time.time() > deadline:
            pytest.fail("timed out waiting")
        time.sleep(0.1)


# -- a stop signal during the periodic evaluation ---------------------------------------------------
def test_sigterm_during_a_periodic_evaluation_stops_at_once_with_a_checkpoint(tmp_path):
    run = tmp_path / "run"
    proc = start("train.py", "env=cartpole", "train.episodes=10", "eval.every_episodes=5", "eval.episodes=100000",
                 "eval.num_envs=1", "train.progress=false", f"hydra.run.dir={run}")
    try:
        wait_for(lambda: len(rows(run / "results" / "episodes.csv")) >= 5)  # the evaluation starts now
        time.sleep(1.0)
        proc.send_signal(signal.SIGTERM)
        t0 = time.time()
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert time.time() - t0 < 20, "the stop waited for the evaluation's 100000 episodes"
    assert proc.returncode == 0 and "Traceback" not in err, err
    assert "SIGTERM during the evaluation" in err
    assert (run / "checkpoints" / "latest.pt").exists()
    assert rows(run / "results" / "train_evaluations.csv") == []  # the cut-short evaluation is dropped
    assert len(rows(run / "results" / "episodes.csv")) == 5


# -- Ctrl-C in evaluate.py ------------------------------------------------------------------------
def test_ctrl_c_in_evaluate_keeps_the_finished_test_episodes(tiny_run):
    proc = start("evaluate.py", f"run={tiny_run}", "episodes=1000000000", "num_envs=1", "progress=false")
    try:
        wait_for(lambda: any((tiny_run / "evaluations").glob("*/.hydra/config.yaml")))
        time.sleep(4.0)  # some episodes finish (a tiny CartPole run's episodes are short)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 0 and "Traceback" not in err, err
    assert "SIGINT: stopped with" in err
    (csv_path,) = (tiny_run / "evaluations").glob("*/evaluations.csv")
    done = rows(csv_path)
    assert len(done) >= 1 and [int(r["test_episode"]) for r in done] == list(range(len(done)))
    assert rows(tiny_run / "results" / "evaluations.csv") == done


# -- a sweep whose fixed settings no trial can run with ---------------------------------------------
def test_a_sweep_with_invalid_fixed_settings_stops_before_its_first_trial(tmp_path):
    from tests.conftest import run_entry

    sweep = tmp_path / "sweep"
    proc = run_entry("train.py", "-m", "+sweep=lr_eps_decay", "schedule.end=0.99", f"hydra.sweep.dir={sweep}",
                     check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
    assert proc.stderr.strip() == ("error: no trial can run with the sweep's fixed settings: schedule.end (0.99) "
                                   "must not exceed schedule.start (0.95)")
    assert not (sweep / "0").exists()


# -- resumes ------------------------------------------------------------------------------------------
def test_a_resume_overrides_keys_that_only_the_runs_own_config_has(tmp_path):
    from tests.conftest import run_entry

    run = tmp_path / "ppo"
    run_entry("train.py", "agent=ppo", "env=gym", "env.id=CartPole-v1", "agent.rollout_steps=16", "train.max_steps=64",
              "train.progress=false", f"hydra.run.dir={run}")
    run_entry("train.py", f"resume={run}", "agent.entropy_coef=0.02", "train.max_steps=96")
    assert "agent.entropy_coef: 0.02" in (run / ".hydra" / "resume_1.yaml").read_text()
    mini = tmp_path / "compass"
    run_entry("train.py", "agent=compass", "env=move2beacon", "train.episodes=1", "train.progress=false",
              f"hydra.run.dir={mini}")
    run_entry("train.py", f"resume={mini}", "agent=compass", "env.step_mul=8", "train.episodes=2")  # its own group
    text = (mini / ".hydra" / "resume_1.yaml").read_text()
    assert "env.step_mul: 8" in text and "agent" not in text.replace("agent=", "")


def test_a_resume_with_nothing_left_to_do_is_refused_and_records_nothing(tiny_run):
    from tests.conftest import run_entry

    latest = (tiny_run / "checkpoints" / "latest.pt").read_bytes()
    proc = run_entry("train.py", f"resume={tiny_run}", "train.episodes=3", check=False)
    assert proc.returncode == 2 and proc.stderr.strip().startswith("error: resume: the run has done 8 episodes")
    assert not list((tiny_run / ".hydra").glob("resume_*.yaml"))
    assert (tiny_run / "checkpoints" / "latest.pt").read_bytes() == latest


def test_a_resume_of_no_run_names_the_resume_key(tmp_path):
    from tests.conftest import run_entry

    proc = run_entry("train.py", f"resume={tmp_path / 'nope'}", check=False)
    assert proc.returncode == 2 and proc.stderr.strip().startswith("error: resume: ")


# -- an env that cannot be built or started ------------------------------------------------------------
@pytest.mark.parametrize("overrides,words", [
    (["env=cartpole", "action_space=compass"], "needs a minigame env"),
    (["agent=grid", "env=collect_mineral_shards", "action_space=grid20", "action_space.per_unit=true",
      "train.episodes=1"], "env.use_feature_units=true"),
])
def test_an_env_that_cannot_start_is_one_line_and_leaves_no_run_directory(tmp_path, overrides, words):
    from tests.conftest import run_entry

    run = tmp_path / "run"
    proc = run_entry("train.py", *overrides, "train.progress=false", f"hydra.run.dir={run}", check=False)
    assert proc.returncode == 2 and proc.stderr.strip().startswith("error: ") and "\n" not in proc.stderr.strip()
    assert words in proc.stderr and not run.exists()


# -- a polite stop of distill.py --------------------------------------------------------------------------
def test_sigterm_of_distill_saves_the_student_at_that_step_and_the_same_command_continues(tmp_path, skill_runs):
    import torch

    from sc2hrl.runs import checkpoints as ckpt
    from tests.conftest import run_entry

    args = [f"skills=[{skill_runs['beacon']}]", "distill.states_per_teacher=300", "distill.agreement_states=50",
            "distill.steps=4000", "distill.save_every=300", "distill.batch_size=32", "distill.test_episodes=1",
            "progress=false"]
    run = tmp_path / "stopped"
    student = run / "checkpoints" / "student.pt"
    proc = start("distill.py", *args, f"hydra.run.dir={run}")
    try:
        wait_for(lambda: student.exists() or proc.poll() is not None, timeout=120)  # the first save: training runs
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 0 and "Traceback" not in err and "SIGTERM: stopped at step" in err, err
    cut = ckpt.load(student)["training"]
    assert cut is not None and 300 <= cut["step"] < 4000
    run_entry("distill.py", *args, f"hydra.run.dir={run}")  # the same command continues to the end
    assert ckpt.load(student)["training"] is None
    reference = tmp_path / "reference"
    run_entry("distill.py", *args, f"hydra.run.dir={reference}")
    got, want = ckpt.load(student)["network"], ckpt.load(reference / "checkpoints" / "student.pt")["network"]
    assert all(torch.equal(got[k], want[k]) for k in want)


# -- an output directory that cannot be written -----------------------------------------------------------
@pytest.mark.parametrize("where", ["a file in the way", "under a file", "/proc"])
def test_an_unwritable_output_directory_is_one_line_before_hydra_starts(tmp_path, where):
    from tests.conftest import run_entry

    blocker = tmp_path / "file"
    blocker.write_text("")
    target = {"a file in the way": blocker, "under a file": blocker / "run", "/proc": "/proc/sc2hrl_run"}[where]
    for args in (["train.py", f"hydra.run.dir={target}"], ["train.py", "-m", f"hydra.sweep.dir={target}", "seed=0,1"]):
        proc = run_entry(*args, check=False)
        assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr
        assert proc.stderr.strip().startswith("error: hydra.") and "\n" not in proc.stderr.strip()


# -- nonsense that passed silently ------------------------------------------------------------------------
@pytest.mark.parametrize("entry,overrides,words", [
    ("train.py", ["env.num_envs=100000"], "at most 1024 envs"),
    ("distill.py", ["skills=[zoo/move2beacon,zoo/move2beacon]"], "named twice"),
])
def test_nonsense_is_refused_in_one_line(tmp_path, entry, overrides, words):
    from tests.conftest import run_entry

    proc = run_entry(entry, *overrides, f"hydra.run.dir={tmp_path / 'run'}", check=False)
    assert proc.returncode == 2 and proc.stderr.strip().startswith("error: ") and words in proc.stderr, proc.stderr
    assert not (tmp_path / "run").exists()


def test_a_distillation_run_named_as_a_teacher_is_one_line(tmp_path, skill_runs):
    from tests.conftest import run_entry

    proc = run_entry("distill.py", f"skills=[{skill_runs['student']}]", "progress=false",
                     f"hydra.run.dir={tmp_path / 'run'}", check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr and proc.stderr.strip().startswith("error: ")
    assert "\n" not in proc.stderr.strip() and not (tmp_path / "run").exists()
