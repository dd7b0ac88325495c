"""Compose every minigame option and the agent presets; run train.py end to end."""

from __future__ import annotations

import csv

import pytest
import torch
from omegaconf import OmegaConf

from sc2hrl.wiring.agents import build_agent
from sc2hrl.wiring.envs import build_env
from tests.conftest import ROOT

from .conftest import TINY

ROOT_CONF = ROOT / "conf"

ENVS = ["move2beacon", "collect_mineral_shards", "defeat_roaches", "complex_domain"]


@pytest.mark.parametrize("env", ENVS)
@pytest.mark.parametrize("overrides", [
    ["agent=compass"],
    ["agent=report_compass"],
    ["agent=grid"],
    ["agent=grid", "action_space=grid20", "action_space.function=Attack_screen", "reward=sparse"],
    ["agent=grid", "action_space=screen", "network.grid=[42,58]", "env.observation.height=42",
     "env.observation.width=58"],
    ["agent=dqn", "network=report_conv", "action_space=compass", "reward=distance", "replay.obs_dtype=uint8"],
])
def test_every_minigame_option_composes_and_builds(compose_train, env, overrides):
    cfg = compose_train(f"env={env}", *overrides, "replay.capacity=64")
    built = build_env(cfg)
    agent = build_agent(cfg, built, torch.device("cpu"))
    obs, info = built.reset(seed=0)
    assert built.observation_space.contains(obs)
    assert 0 <= agent.act(obs, info) < built.action_space.n
    if cfg.env.expert is not None:
        assert 0 <= agent.expert(obs, info) < built.action_space.n
    built.close()


def test_agent_presets_carry_the_reports_hyperparameters(compose_train):
    c = compose_train("agent=report_compass", "env=move2beacon")
    assert (c.agent.batch_size, c.optim.lr, c.schedule.end, c.schedule.decay) == (32, 2e-4, 0.05, 80000)
    assert (c.action_space._target_.rsplit(".", 1)[1], c.reward._target_.rsplit(".", 1)[1]) == ("compass", "diff")
    assert (c.action_space.directions, c.reward.weight, c.network._target_) == (4, 1.0, "sc2hrl.networks.ReportConvNet")
    assert c.env.observation._target_.endswith("UnitLayer") and c.replay.obs_dtype == "uint8"
    r = compose_train("experiment=report/compass_m2b")
    assert (r.replay.capacity, r.agent.policy.gamma, r.action_space.directions) == (1000000, 0.99, 4)
    assert r.env.observation._target_.endswith("UnitLayer") and r.network._target_.endswith("ReportConvNet")
    n = compose_train("agent=compass", "env=move2beacon")  # ours: egocentric, 8 directions, MLP
    assert n.env.observation._target_.endswith("Egocentric") and n.action_space.directions == 8
    g = compose_train("agent=grid", "env=move2beacon", "action_space=grid20")
    assert OmegaConf.to_container(g.network, resolve=True)["grid"] == [20, 20]
    assert (g.optim.lr, g.reward._target_.rsplit(".", 1)[1]) == (1e-4, "distance")
    # the command line still wins over a preset
    assert compose_train("agent=compass", "env=move2beacon", "optim.lr=0.01", "reward=sparse").optim.lr == 0.01


def test_misspelt_env_key_fails_at_composition(compose_train):
    with pytest.raises(Exception, match="screen_sise"):
        compose_train("env=move2beacon", "env.screen_sise=32")


@pytest.mark.slow
def test_train_compass_on_move_to_beacon_smoke(run_train, tmp_path):
    run = tmp_path / "run"
    run_train("agent=compass", "env=move2beacon", "env.game_steps_per_episode=480", *TINY,
              "eval.every_episodes=1", f"hydra.run.dir={run}")
    assert (run / "checkpoints" / "latest.pt").exists() and (run / "checkpoints" / "best.pt").exists()
    rows = list(csv.DictReader(open(run / "results" / "episodes.csv")))
    assert len(rows) == 2 and int(rows[-1]["step"]) == 120 and rows[-1]["loss"] not in ("", "nan")
    state = torch.load(run / "checkpoints" / "latest.pt", weights_only=False)
    assert state["agent"]["steps"] == 120  # 60 steps per 480-loop episode; updates from step 20


@pytest.mark.slow
def test_train_grid_supervised_on_collect_mineral_shards_smoke(run_train, tmp_path):
    run = tmp_path / "run"
    run_train("agent=grid", "env=collect_mineral_shards", "action_space=grid20", "agent.supervised_episodes=1",
              "env.observation.height=20", "env.observation.width=20", "env.game_steps_per_episode=800",
              *TINY, f"hydra.run.dir={run}")
    rows = list(csv.DictReader(open(run / "results" / "episodes.csv")))
    assert float(rows[0]["score"]) >= 10  # the nearest-shard expert acted in the first episode (100 steps)
    assert rows[-1]["loss"] not in ("", "nan")


@pytest.mark.sc2
def test_train_on_the_sc2_backend_with_the_mock_env(run_train, tmp_path):
    run = tmp_path / "run"
    run_train("agent=compass", "env=move2beacon", "env.backend=sc2",
              "env.sc2_env_class=pysc2.env.mock_sc2_env.SC2TestEnv", *TINY, "train.episodes=3",
              "agent.learning_starts=5", "agent.batch_size=4", f"hydra.run.dir={run}")
    rows = list(csv.DictReader(open(run / "results" / "episodes.csv")))
    assert [int(r["length"]) for r in rows] == [10, 10, 10]  # the mock's 10-step episodes
    assert rows[-1]["loss"] not in ("", "nan")


def test_train_without_the_game_fails_with_one_line(run_train, tmp_path):
    proc = run_train("env=move2beacon", "env.backend=sc2", f"hydra.run.dir={tmp_path / 'run'}", check=False,
                     env={"SC2PATH": str(tmp_path / "nowhere")})
    # exit code 2 and an `error:` prefix once build_env unwraps Hydra's InstantiationException (lead);
    # until then Hydra prints the same line after its "Error in call to target" header, exit code 1
    assert proc.returncode != 0
    lines = [line for line in proc.stderr.splitlines() if "StarCraft II not found" in line]
    assert len(lines) == 1 and "SC2PATH" in lines[0] and "env.backend=embedded" in lines[0]
    assert "Traceback" not in proc.stderr


@pytest.mark.parametrize("name", ["report/compass_m2b", "report/grid_m2b", "report/grid_cms", "report/grid_dr",
                                  "ablations/best_compass_m2b", "ablations/best_grid_m2b", "move2beacon"])
def test_minigame_experiment_files_compose_and_build(compose_train, name):
    from sc2hrl.config.validate import validate_train

    cfg = compose_train(f"experiment={name}")
    validate_train(cfg)
    small = compose_train(f"experiment={name}", "replay.capacity=256")  # the report's replays are GBs
    env = build_env(small)
    build_agent(small, env, torch.device("cpu"))
    kind = small.action_space._target_.rsplit(".", 1)[1]
    n = small.action_space.get("directions", 4) if kind == "compass" else \
        small.action_space.get("rows", 0) * small.action_space.get("cols", 0)
    assert env.action_space.n == n


def _benchmark_tasks():
    import importlib
    import sys

    from tests.conftest import ROOT

    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        return importlib.import_module("minigame_learning")
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))


def test_every_benchmark_task_is_a_preset_with_a_few_overrides(compose_train):
    """benchmarks/minigame_learning.py names presets, never re-spells one: each task composes from its
    preset and at most a few overrides, the recommended ones from their preset alone, every preset of
    a task exists, and no two tasks train the same config."""
    from omegaconf import OmegaConf

    bench = _benchmark_tasks()
    seen = {}
    for name, task in bench.TASKS.items():
        assert (ROOT_CONF / "experiment" / f"{task.preset}.yaml").is_file(), name
        assert len(task.overrides) <= 7 and task.map in bench.MAPS, name
        cfg = OmegaConf.to_yaml(compose_train(*task.command()))
        assert cfg not in seen, f"{name} trains the config of {seen.get(cfg)}"
        seen[cfg] = name
    for name in bench.RECOMMENDED:
        assert bench.TASKS[name].preset == name and not bench.TASKS[name].overrides
    assert set(bench.RENAMED.values()) <= set(bench.TASKS)


def test_a_task_that_extends_another_resumes_its_config_with_its_own_overrides_only():
    """A task continuing another's runs (``extends``): the same preset and every override of the task it
    extends, so its resume (``train.py resume=<copy> <added>``) trains the config its own command names."""
    bench = _benchmark_tasks()
    extending = {name: t for name, t in bench.TASKS.items() if t.extends}
    assert extending, "no task extends another"
    for name, task in extending.items():
        base = bench.TASKS[task.extends]
        assert task.preset == base.preset and task.map == base.map, name
        assert set(base.overrides) <= set(task.overrides), name
        assert task.added() and not set(task.added()) & set(base.overrides), name
    assert bench.TASKS["sc2le_1m/dzb"].added() == ["train.max_steps=1000000"]
    assert bench.TASKS["sc2le_1m/dzb"].extends == "sc2le/dzb"
    assert bench.TASKS["sc2le/dzb"].added() == bench.TASKS["sc2le/dzb"].overrides  # extends nothing: all its own
