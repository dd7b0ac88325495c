"""Helpers of the sweeper tests: run a sweep of the tiny app (or train.py) in a subprocess."""

import os
import subprocess
import sys
from pathlib import Path

import optuna
import pytest

REPO = Path(__file__).resolve().parents[2]
APP = Path(__file__).resolve().parent / "app" / "app.py"


def sweep_env() -> dict:
    """The environment of a sweep subprocess: the source tree first on the path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env["HYDRA_FULL_ERROR"] = "1"
    for key in ("SC2HRL_OPTUNA_STORAGE", "SC2HRL_OPTUNA_STUDY", "SC2HRL_OPTUNA_TRIAL"):
        env.pop(key, None)
    return env


def app_command(sweep_dir: Path, *overrides: str) -> list[str]:
    """The command line of a tiny-app sweep into ``sweep_dir``."""
    return [sys.executable, str(APP), "-m", "--config-name=optuna_tiny", f"hydra.sweep.dir={sweep_dir}", *overrides]


def run_app(sweep_dir: Path, *overrides: str, check: bool = True, timeout: float = 120) -> subprocess.CompletedProcess:
    """Run a tiny-app sweep to its end; fail the test with its output when it fails."""
    proc = subprocess.run(
        app_command(sweep_dir, *overrides), cwd=sweep_dir.parent, env=sweep_env(),
        capture_output=True, text=True, timeout=timeout,
    )
    if check and proc.returncode != 0:
        pytest.fail(f"sweep failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc


def load_study(storage: str, name: str = "app") -> optuna.Study:
    """The study a sweep left in ``storage``."""
    return optuna.load_study(study_name=name, storage=storage)


def states(study: optuna.Study) -> dict:
    """Trial number -> state name."""
    return {t.number: t.state.name for t in study.get_trials(deepcopy=False)}
