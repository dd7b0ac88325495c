"""Fault tests work on copies of one finished tiny run (training it once per session)."""

import shutil

import pytest

from tests.conftest import TINY, run_entry


@pytest.fixture(scope="session")
def _pristine_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("pristine") / "run"
    run_entry("train.py", *TINY, "eval.every_episodes=4", "eval.episodes=2", f"hydra.run.dir={run}")
    return run


@pytest.fixture
def tiny_run(_pristine_run, tmp_path):
    """A finished tiny CartPole run (8 episodes, checkpoints every 4), a fresh copy per test."""
    run = tmp_path / "run"
    shutil.copytree(_pristine_run, run)
    (run / ".lock").unlink(missing_ok=True)
    return run
