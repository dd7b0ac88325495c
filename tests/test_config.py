"""Compose and instantiate every option of every group and every experiment file."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from sc2hrl.config.errors import ConfigError
from sc2hrl.config.store import register_configs
from sc2hrl.config.validate import validate_train
from sc2hrl.wiring.agents import build_agent
from sc2hrl.wiring.envs import build_env, build_vector_env
from tests.conftest import ROOT, run_entry

CONF = ROOT / "conf"
GROUPS = ["env", "agent", "network", "optim", "action_space", "reward", "replay", "schedule"]
register_configs()


def options(group):
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


def compose_train(*overrides):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose("train", overrides=list(overrides))


def test_every_group_has_options():
    for group in GROUPS:
        assert options(group), group


MINIGAME = ["env=move2beacon", "action_space=compass", "reward=diff", "network=small_conv"]
# options that only make sense beside others: each is composed with the partners it needs
PARTNERS = {
    "env": {o: ["action_space=compass", "reward=diff", "network=small_conv"]
            for o in ("move2beacon", "collect_mineral_shards", "defeat_roaches", "complex_domain",
                      "find_and_defeat_zerglings", "defeat_zerglings_and_banelings", "collect_minerals_and_gas",
                      "build_marines")},
    "agent": {"compass": ["env=move2beacon"], "report_compass": ["env=move2beacon"], "grid": ["env=move2beacon"],
              "hdrln": ["env=complex_domain", "agent.skills.kind=scripted"],
              "hdrln_toy": ["agent.skills.kind=none"]},  # its skill runs: the toy test of test_hierarchy_entrypoints
    "action_space": {**{o: MINIGAME[:1] + MINIGAME[2:] for o in ("compass", "grid", "grid20", "screen", "targets")},
                     "pysc2": ["env=move2beacon", "agent=ppo", "network=sc2le", "env.screen_size=16"]},
    "reward": {o: MINIGAME[:2] + MINIGAME[3:] for o in ("sparse", "distance", "diff", "combat")},
    "network": {"small_conv": MINIGAME[:3], "fully_conv": ["env=move2beacon", "action_space=grid20", "reward=diff",
                                                           "network.grid=[20,20]"],
                "report_conv": ["env=move2beacon", "action_space=compass", "reward=diff"],
                "sc2le": ["env=move2beacon", "agent=ppo", "action_space=pysc2", "env.screen_size=16"]},
}


@pytest.mark.parametrize("group,option", [(g, o) for g in GROUPS for o in options(g)])
def test_compose_and_instantiate_each_option(group, option):
    partners = PARTNERS.get(group, {}).get(option, [])
    ppo = (group, option) in (("agent", "ppo"), ("agent", "a2c"), ("network", "sc2le"), ("action_space", "pysc2"))
    small = [] if ppo else ["replay.capacity=1000"]  # ppo has no replay
    cfg = compose_train(*partners, f"{group}={option}", *small)
    assert OmegaConf.is_struct(cfg)
    validate_train(cfg)
    env = build_env(cfg)
    agent = build_agent(cfg, env, torch.device("cpu"))
    obs, info = env.reset(seed=0)
    action = agent.act(obs, info)
    if isinstance(env.action_space, gym.spaces.MultiDiscrete):  # a pysc2 call: a function and its arguments
        assert env.action_space.contains(np.asarray(action, dtype=env.action_space.dtype))
    else:
        assert 0 <= action < env.action_space.n


EXPERIMENTS = sorted(str(p.relative_to(CONF / "experiment").with_suffix("")) for p in (CONF / "experiment").rglob("*.yaml")
                     if "overlay" not in p.parts and not ("report" in p.parts and p.stem == "dqn"))  # fragments


@pytest.mark.parametrize("name", EXPERIMENTS)
def test_experiment_files_compose_and_build(name, request):
    extra = []
    if name.split("/")[-1] in ("hdrln_array", "hdrln_array_units", "hdrln_distilled"):  # their skill runs: zoo/
        runs = request.getfixturevalue("skill_runs")
        extra = [f"agent.skills.runs=[{runs['beacon']},{runs['roaches']}]", f"agent.skills.student={runs['student']}"]
    cfg = compose_train(f"experiment={name}", *extra)
    if cfg.replay is not None:  # the report's replays need GBs; actor-critic presets have none
        cfg = compose_train(f"experiment={name}", "replay.capacity=1000", *extra)
    validate_train(cfg)
    env = build_vector_env(cfg) if cfg.env.get("batched", False) else build_env(cfg)
    build_agent(cfg, env, torch.device("cpu"))


def test_struct_mode_rejects_unknown_key():
    from hydra.errors import ConfigCompositionException

    with pytest.raises(ConfigCompositionException):
        compose_train("optim.lrr=1")
    with pytest.raises(ConfigCompositionException):
        compose_train("schedule.decayy=3")


def test_schema_rejects_wrong_type():
    from hydra.errors import ConfigCompositionException

    with pytest.raises(ConfigCompositionException):
        compose_train("agent.batch_size=lots")
    with pytest.raises(ConfigCompositionException):
        compose_train("agent.policy.loss=l3")


@pytest.mark.parametrize("override,key", [
    ("optim.lr=-1e-4", "optim.lr"),
    ("schedule.end=0.99", "schedule.end"),
    ("agent.batch_size=5000", "agent.batch_size"),
    ("agent.policy.gamma=1.5", "agent.policy.gamma"),
    ("train.episodes=0", "train.episodes"),
])
def test_semantic_errors_name_the_key(override, key):
    cfg = compose_train(override, "replay.capacity=1000")
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        validate_train(cfg)


@pytest.mark.parametrize("overrides,expect", [
    (["optim.lrr=1"], "lrr"),
    (["env=nonsense"], "nonsense"),
    (["optim.lr=-1"], "error: optim.lr must be > 0"),
    (["agent.batch_size=64", "replay.capacity=32"], "error: agent.batch_size (64) must not exceed"),
])
def test_cli_fails_before_any_work(tmp_path, overrides, expect):
    proc = run_entry("train.py", *overrides, f"hydra.run.dir={tmp_path / 'run'}", check=False, timeout=120)
    assert proc.returncode != 0
    assert expect in proc.stderr
    assert not (tmp_path / "run" / "checkpoints").exists()
    if expect.startswith("error:"):  # our own checks: one line, no traceback
        assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_experiment_overrides_the_primary_config():
    cfg = compose_train("experiment=report/cartpole")
    assert cfg.eval.every_episodes == 300 and cfg.eval.episodes == 50
    assert cfg.replay.capacity == 2_000_000 and cfg.optim.lr == 1e-4
    assert compose_train("experiment=report/cartpole", "eval.episodes=5").eval.episodes == 5
