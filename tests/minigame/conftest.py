"""Helpers of the minigame tests: composing the real config and running train.py.

Two wiring steps belong to the lead and may not have landed yet; until they do, these helpers
apply them locally (and do nothing once they are in place):

1. ``register_minigame_configs`` is called from ``sc2hrl.config.schemas.register_configs``.
   Here: called before composing, and first thing in the child processes of train.py
   (``tests.forked.minigame_configs``).
2. ``conf/train.yaml`` lists ``agent`` after network/optim/action_space/reward, so that the
   agent presets can override those groups. Here: a copy of ``conf/`` with that order.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.config_store import ConfigStore

import sc2hrl  # noqa: F401 - pysc2 workarounds first
from sc2hrl.config.store import register_configs
from sc2hrl.envs.minigame_schema import register_minigame_configs
from tests.forked import run_script

ROOT = Path(__file__).resolve().parents[2]
TINY = ["train.episodes=2", "agent.learning_starts=20", "agent.batch_size=8", "replay.capacity=1000",
        "train.model_save_period=1", "train.progress=false", "eval.episodes=1", "eval.num_envs=1"]


def register() -> None:
    register_configs()
    register_minigame_configs(ConfigStore.instance())


def _agent_last(train_yaml: str) -> str:
    """train.yaml with the ``- agent:`` default moved right after ``- reward:`` (if it is before)."""
    lines = train_yaml.splitlines(keepends=True)
    agent = next(i for i, line in enumerate(lines) if line.strip().startswith("- agent:"))
    reward = next(i for i, line in enumerate(lines) if line.strip().startswith("- reward:"))
    if agent > reward:
        return train_yaml
    moved = lines.pop(agent)
    lines.insert(reward, moved)  # reward's index dropped by one after the pop
    return "".join(lines)


@pytest.fixture(scope="session")
def conf_dir(tmp_path_factory) -> Path:
    """conf/ as the lead will wire it (see the module docstring)."""
    train = (ROOT / "conf" / "train.yaml").read_text()
    if _agent_last(train) == train:
        return ROOT / "conf"
    out = tmp_path_factory.mktemp("conf") / "conf"
    shutil.copytree(ROOT / "conf", out)
    (out / "train.yaml").write_text(_agent_last(train))
    return out


@pytest.fixture
def compose_train(conf_dir):
    """``compose_train(*overrides)``: the composed train config."""
    register()

    def _compose(*overrides: str):
        with initialize_config_dir(str(conf_dir), version_base="1.3"):
            return compose("train", overrides=list(overrides))

    return _compose


@pytest.fixture
def run_train(conf_dir):
    """``run_train(*overrides)``: ``python train.py`` with the minigame schemas registered first
    (``tests.forked.minigame_configs``), checked for exit 0."""

    def _run(*overrides: str, check: bool = True, timeout: int = 120, env: dict | None = None):
        args = [str(ROOT / "train.py"), f"--config-path={conf_dir}", *overrides]
        proc = run_script(args, ROOT, {**os.environ, "HYDRA_FULL_ERROR": "0", **(env or {})}, timeout,
                          prelude="minigame_configs")
        if check and proc.returncode != 0:
            pytest.fail(f"train.py {' '.join(overrides)} exited {proc.returncode}\n{proc.stdout}\n{proc.stderr}")
        return proc

    return _run
