"""Eight defects found by hardening, each reproduced by its command, and kept fixed."""

import signal
import subprocess
import sys
import time

import optuna
import pytest
import torch

from sc2hrl.runs import checkpoints as ckpt
from tests.conftest import ROOT, run_entry

pytestmark = pytest.mark.faults


def csv_column(path, name):
    import csv

    with open(path, newline="") as f:
        return [row[name] for row in csv.DictReader(f)]


def one_line_error(proc, *words):
    """Exit 2-3, a single ``error:`` line naming ``words``, no traceback."""
    err = proc.stderr.strip()
    assert proc.returncode != 0 and "Traceback" not in err, err
    assert err.startswith("error: ") and "\n" not in err, err
    for w in words:
        assert w in err, err
    return err


def weights_finite(path) -> bool:
    state = ckpt.load(path)["agent"]["policy"]["network"]
    return all(torch.isfinite(v).all() for v in state.values())


# -- 1. a NaN loss ------------------------------------------------------------------------------
def test_a_diverged_loss_stops_training_and_latest_keeps_the_last_finite_state(tmp_path):
    run = tmp_path / "run"
    proc = run_entry("train.py", "optim.lr=1e6", "agent.policy.loss=mse", "agent.policy.grad_clip=0",
                     "agent.learning_starts=100", "train.episodes=30", "train.model_save_period=1",
                     "train.progress=false", f"hydra.run.dir={run}", check=False)
    one_line_error(proc, "diverged", "env steps")
    assert proc.returncode == 3
    assert weights_finite(run / "checkpoints" / "latest.pt")
    assert "nan" not in csv_column(run / "results" / "episodes.csv", "return")


@pytest.mark.parametrize("value", ["inf", "nan", "-1"])
def test_a_non_finite_or_negative_lr_is_refused_and_leaves_no_run_directory(tmp_path, value):
    run = tmp_path / "run"
    proc = run_entry("train.py", f"optim.lr={value}", f"hydra.run.dir={run}", check=False)
    one_line_error(proc, "optim.lr")
    assert proc.returncode == 2 and not run.exists()


# -- 2. a diverged sweep trial ------------------------------------------------------------------
def test_a_diverged_sweep_trial_is_recorded_as_fail_and_the_sweep_goes_on(tmp_path):
    from tests.sweeper.sweeper_helpers import sweep_env

    sweep = tmp_path / "sweep"
    cmd = [sys.executable, str(ROOT / "train.py"), "-m", "+sweep=lr_eps_decay", f"hydra.sweep.dir={sweep}",
           "hydra.sweeper.n_trials=2", "hydra.sweeper.plots=false", "train.episodes=6", "optim.lr=1e6",
           "agent.policy.loss=mse", "agent.policy.grad_clip=0", "agent.learning_starts=10", "train.progress=false"]
    proc = subprocess.run(cmd, cwd=tmp_path, env=sweep_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    study = optuna.load_study(study_name="lr_eps_decay-cartpole-dqn", storage=f"sqlite:///{sweep / 'optuna.db'}")
    assert [t.state.name for t in study.trials] == ["FAIL", "FAIL"]
    assert all("diverged" in t.user_attrs.get("fail_reason", "") for t in study.trials), study.trials[0].user_attrs


# -- 3, 4. resume and the run's saved config ------------------------------------------------------
def test_resume_into_its_own_directory_never_rewrites_the_saved_config(tiny_run):
    config = tiny_run / ".hydra" / "config.yaml"
    before = config.read_bytes()
    run_entry("train.py", f"resume={tiny_run}", f"hydra.run.dir={tiny_run}", "train.episodes=10")
    run_entry("train.py", f"resume={tiny_run}", "train.episodes=11")
    assert config.read_bytes() == before
    assert (tiny_run / ".hydra" / "resume_1.yaml").read_text().strip() == "values:\n  train.episodes: 10"
    assert (tiny_run / ".hydra" / "resume_2.yaml").is_file()
    assert ckpt.load(tiny_run / "checkpoints" / "latest.pt")["agent"]["episodes"] == 11
    from sc2hrl.config.run_config import load_run_config

    assert load_run_config(tiny_run)[1].train.episodes == 11  # the config seen later: saved + resumes


def test_a_refused_resume_writes_nothing_and_the_run_still_resumes(tiny_run, tmp_path):
    before = {p.name: p.read_bytes() for p in (tiny_run / ".hydra").iterdir()}
    outputs = sorted((ROOT / "outputs").rglob("*")) if (ROOT / "outputs").exists() else []
    proc = run_entry("train.py", f"resume={tiny_run}", "optim.lr=-1", check=False)
    one_line_error(proc, "optim.lr")
    assert {p.name: p.read_bytes() for p in (tiny_run / ".hydra").iterdir()} == before
    assert (sorted((ROOT / "outputs").rglob("*")) if (ROOT / "outputs").exists() else []) == outputs
    run_entry("train.py", f"resume={tiny_run}", "train.episodes=9")


# -- 5. results rows after a hard kill -----------------------------------------------------------
def test_resume_cuts_results_rows_back_to_the_checkpoint(tiny_run):
    """As after a kill -9 between two checkpoints: latest.pt is episode 4, the CSVs went on to 8."""
    cp = tiny_run / "checkpoints"
    (cp / "latest.pt").write_bytes((cp / "ep_000004.pt").read_bytes())
    (cp / "latest.pt.tmp").write_bytes(b"half a checkpoint")  # a write cut short
    run_entry("train.py", f"resume={tiny_run}")
    assert csv_column(tiny_run / "results" / "episodes.csv", "episode") == [str(i) for i in range(1, 9)]
    assert csv_column(tiny_run / "results" / "train_evaluations.csv", "episode") == ["4", "8"]
    assert not list(cp.glob("*.tmp"))


# -- 6. one line, never a traceback ---------------------------------------------------------------
@pytest.mark.parametrize("damage", ["truncated", "empty", "foreign"])
def test_resume_with_a_damaged_latest_is_one_line(tiny_run, damage):
    latest = tiny_run / "checkpoints" / "latest.pt"
    data = latest.read_bytes()
    latest.write_bytes({"truncated": data[: len(data) // 2], "empty": b"", "foreign": b"not a checkpoint"}[damage])
    proc = run_entry("train.py", f"resume={tiny_run}", check=False)
    one_line_error(proc, "latest.pt")


@pytest.mark.parametrize("entry", ["train.py", "evaluate.py"])
def test_a_garbage_saved_config_is_one_line(tiny_run, entry):
    (tiny_run / ".hydra" / "config.yaml").write_text("{agent: [unclosed\n")
    key = "resume" if entry == "train.py" else "run"
    proc = run_entry(entry, f"{key}={tiny_run}", check=False)
    one_line_error(proc, "config.yaml")


def test_a_checkpoint_of_another_network_is_one_line(tiny_run):
    proc = run_entry("train.py", f"resume={tiny_run}", "network.hidden=[32]", check=False)
    one_line_error(proc, "does not fit")


@pytest.mark.parametrize("override,key", [("optim.lr=abc", "optim.lr"), ("optim.eps=abc", "optim.eps")])
def test_a_wrong_type_fails_at_composition_without_a_traceback(tmp_path, override, key):
    run = tmp_path / "run"
    proc = run_entry("train.py", override, f"hydra.run.dir={run}", check=False)
    assert proc.returncode != 0 and "Traceback" not in proc.stderr and key in proc.stderr
    assert not run.exists()


def test_a_full_disk_is_one_error_and_leaves_the_previous_checkpoint(tmp_path, monkeypatch):
    import errno

    path = tmp_path / "latest.pt"
    ckpt.save_atomic({"step": 1}, path)

    def full(obj, f, *a, **k):
        with open(f, "wb") as out:
            out.write(b"part")
        raise RuntimeError("write failed") from OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(torch, "save", full)
    with pytest.raises(ckpt.CheckpointError, match="the disk is full"):
        ckpt.save_atomic({"step": 2}, path)
    monkeypatch.undo()
    assert ckpt.load(path) == {"step": 1} and not list(tmp_path.glob("*.tmp"))


def test_a_second_ctrl_c_is_one_line(tmp_path):
    """The loop raised KeyboardInterrupt (the second signal): one line, exit 130."""
    run = tmp_path / "run"
    script = tmp_path / "second_ctrl_c.py"
    script.write_text(
        "import runpy, sys\n"
        "from sc2hrl.loops.train import Trainer\n"
        "def interrupted(self):\n    raise KeyboardInterrupt\n"
        "Trainer.run = interrupted\n"
        f"sys.argv = [{str(ROOT / 'train.py')!r}, 'train.episodes=3', 'train.progress=false', 'hydra.run.dir={run}']\n"
        f"runpy.run_path({str(ROOT / 'train.py')!r}, run_name='__main__')\n")
    proc = subprocess.run([sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 130 and "Traceback" not in proc.stderr, proc.stderr
    assert proc.stderr.strip().startswith("error: interrupted twice")


# -- 7. two trainings into one directory ----------------------------------------------------------
def test_a_second_training_into_a_directory_in_use_is_refused(tmp_path):
    run = tmp_path / "run"
    first = subprocess.Popen([sys.executable, str(ROOT / "train.py"), "train.episodes=100000", "train.progress=false",
                              f"hydra.run.dir={run}"], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    try:
        deadline = time.time() + 60
        while not (run / "results" / "episodes.csv").exists() and time.time() < deadline:
            time.sleep(0.2)
        config = (run / ".hydra" / "config.yaml").read_bytes()
        for args in ([f"hydra.run.dir={run}"], [f"resume={run}"]):
            one_line_error(run_entry("train.py", *args, check=False), "in use")
        assert (run / ".hydra" / "config.yaml").read_bytes() == config and first.poll() is None
    finally:
        first.send_signal(signal.SIGINT)
        out, err = first.communicate(timeout=60)
    assert first.returncode == 0 and "Traceback" not in err

    with open(run / "results" / "train_evaluations.csv") if (run / "results" / "train_evaluations.csv").exists() \
            else open(run / "results" / "episodes.csv") as f:
        assert sum(1 for line in f if line.startswith("episode")) == 1  # one header: one writer


# -- 8. accepted nonsense -------------------------------------------------------------------------
@pytest.mark.parametrize("overrides,key", [
    (["network.hidden=[]"], "network.hidden"),
    (["agent=compass", "env=move2beacon", "env.screen_size=7"], "env.screen_size"),
    (["+foo=1"], "foo"),
    (["+agent.foo=1"], "foo"),
    (["env=move2beacon", "agent=compass", "env.num_envs=2", "env.batched=true", "env.minimap_size=32"],
     "env.minimap_size"),
    (["env.num_envs=2", "train.save_replay=true"], "train.save_replay"),
])
def test_nonsense_is_refused_with_one_line_and_no_run_directory(tmp_path, overrides, key):
    run = tmp_path / "run"
    proc = run_entry("train.py", *overrides, f"hydra.run.dir={run}", check=False)
    one_line_error(proc, key)
    assert proc.returncode == 2 and not run.exists()


@pytest.mark.parametrize("override,key", [("num_envs=0", "num_envs"), ("episodes=0", "episodes"), ("gif=-1", "gif")])
def test_evaluate_refuses_nonsense_and_writes_nothing(tiny_run, override, key):
    before = sorted(p.relative_to(tiny_run) for p in tiny_run.rglob("*"))
    proc = run_entry("evaluate.py", f"run={tiny_run}", override, check=False)
    one_line_error(proc, key)
    assert sorted(p.relative_to(tiny_run) for p in tiny_run.rglob("*")) == before


def test_failing_evaluate_resume_and_distill_leave_no_outputs_folder(tmp_path):
    for entry, arg in (("evaluate.py", f"run={tmp_path / 'nope'}"), ("train.py", f"resume={tmp_path / 'nope'}"),
                       ("distill.py", f"skills=[{tmp_path / 'nope'}]")):
        proc = subprocess.run([sys.executable, str(ROOT / entry), arg], cwd=tmp_path, capture_output=True, text=True,
                              timeout=120)
        one_line_error(proc)
        assert sorted(p.name for p in tmp_path.iterdir()) == [], (entry, list(tmp_path.rglob("*")))


@pytest.mark.parametrize("damage", ["truncated", "empty", "foreign"])
def test_evaluate_of_a_damaged_checkpoint_is_one_line_and_writes_nothing(tiny_run, damage):
    latest = tiny_run / "checkpoints" / "latest.pt"
    data = latest.read_bytes()
    latest.write_bytes({"truncated": data[: len(data) // 2], "empty": b"", "foreign": b"not a checkpoint"}[damage])
    proc = run_entry("evaluate.py", f"run={tiny_run}", "episodes=1", check=False)
    one_line_error(proc, "latest.pt")
    assert not (tiny_run / "evaluations").exists()


@pytest.mark.parametrize("damage", ["config", "checkpoint", "toy"])
def test_distill_from_a_damaged_or_wrong_teacher_is_one_line_and_leaves_no_run(tiny_run, skill_runs, tmp_path,
                                                                              damage):
    import shutil

    teacher = tiny_run  # a toy run: a teacher only for an mlp student
    if damage != "toy":
        teacher = tmp_path / "teacher"
        shutil.copytree(skill_runs["beacon"], teacher)
    if damage == "config":
        (teacher / ".hydra" / "config.yaml").write_text(": : :\n")
    elif damage == "checkpoint":
        for p in (teacher / "checkpoints").glob("*.pt"):
            p.write_bytes(b"")
    out = tmp_path / "student"
    proc = run_entry("distill.py", f"skills=[{teacher}]", f"hydra.run.dir={out}", check=False)
    one_line_error(proc, {"config": "config.yaml", "checkpoint": "checkpoint", "toy": "network.kind=mlp"}[damage])
    assert not out.exists()
