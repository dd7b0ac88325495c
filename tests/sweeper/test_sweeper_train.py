"""The real entry point under the Optuna sweeper: conf/sweep/lr_eps_decay.yaml, a tiny budget."""

import signal
import subprocess
import sys
import time

import optuna
import pytest
import yaml
from sweeper_helpers import REPO, sweep_env

from sc2hrl.sweeps import aggregate


def test_the_installed_package_provides_the_plugin(tmp_path):
    """Hydra finds the sweeper without the source tree on the path (an installed sc2hrl)."""
    env = sweep_env()
    env.pop("PYTHONPATH")
    code = ("from hydra.core.plugins import Plugins; from hydra.plugins.sweeper import Sweeper; "
            "print([p.__qualname__ for p in Plugins.instance().discover(Sweeper)])")
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert "OptunaSweeper" in out.stdout, out.stdout + out.stderr


@pytest.mark.slow
def test_lr_eps_decay_sweep_of_train_py(tmp_path):
    sweep = tmp_path / "sweep"
    cmd = [sys.executable, str(REPO / "train.py"), "-m", "+sweep=lr_eps_decay", f"hydra.sweep.dir={sweep}",
           "hydra.sweeper.n_trials=2", "hydra.sweeper.pruner.n_warmup_steps=0", "train.episodes=3",
           "eval.every_episodes=1", "eval.episodes=1", "eval.num_envs=1", "train.model_save_period=3"]
    proc = subprocess.run(cmd, cwd=tmp_path, env=sweep_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    study = optuna.load_study(study_name="lr_eps_decay-cartpole-dqn", storage=f"sqlite:///{sweep / 'optuna.db'}")
    assert [t.state.name for t in study.trials] == ["COMPLETE", "COMPLETE"]
    for t in study.trials:
        run = sweep / str(t.number)
        cfg = yaml.safe_load((run / ".hydra" / "config.yaml").read_text())
        assert cfg["optim"]["lr"] == t.params["optim.lr"] and cfg["schedule"]["decay"] == t.params["schedule.decay"]
        assert t.intermediate_values.keys() == {1, 2, 3}  # every evaluation reached the trial
        assert (run / "results" / "episodes.csv").exists() and any((run / "checkpoints").iterdir())
    assert yaml.safe_load((sweep / "optimization_results.yaml").read_text())["best_value"] == study.best_value
    assert (sweep / "plots" / "contour.png").exists()
    assert sorted(p.name for p in (sweep / "tb").glob("trial_*")) == ["trial_0000", "trial_0001"]
    assert aggregate.main([str(sweep)]) == 0
    assert (sweep / "aggregate" / "learning_curve.png").exists()


@pytest.mark.slow
def test_ctrl_c_stops_a_train_py_sweep_and_keeps_the_interrupted_run_resumable(tmp_path):
    sweep = tmp_path / "sweep"
    cmd = [sys.executable, str(REPO / "train.py"), "-m", "+sweep=lr_eps_decay", f"hydra.sweep.dir={sweep}",
           "hydra.sweeper.n_trials=3", "hydra.sweeper.plots=false", "train.episodes=100000"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=sweep_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 120
    while not (sweep / "0" / "results" / "episodes.csv").exists() and time.time() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 130, out
    study = optuna.load_study(study_name="lr_eps_decay-cartpole-dqn", storage=f"sqlite:///{sweep / 'optuna.db'}")
    assert [t.state.name for t in study.trials] == ["FAIL"]
    assert study.trials[0].user_attrs["discarded"].startswith("interrupted")
    assert (sweep / "0" / "checkpoints" / "latest.pt").exists()  # the run ended politely
