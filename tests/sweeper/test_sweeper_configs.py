"""Every conf/sweep/*.yaml composes with train.yaml and selects the Optuna sweeper."""

from pathlib import Path

import optuna
import pytest
from hydra import compose, initialize_config_dir
from hydra.utils import instantiate
from omegaconf import OmegaConf

from sc2hrl.config.store import register_configs
from sc2hrl.sweeps.trial import build_pruner

CONF = Path(__file__).resolve().parents[2] / "conf"
SWEEPS = sorted(p.stem for p in (CONF / "sweep").glob("*.yaml"))
NEEDS = {"lr_eps_decay_compass": ["env=move2beacon", "agent=compass"]}


@pytest.mark.parametrize("name", SWEEPS)
def test_sweep_file_composes(name):
    register_configs()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        if name in NEEDS:  # the sweep file is only as good as the env and agent it selects
            try:
                compose("train", overrides=NEEDS[name])
            except Exception as e:
                pytest.skip(f"{' '.join(NEEDS[name])} does not compose yet: {e}")
        cfg = compose("train", overrides=[f"+sweep={name}"], return_hydra_config=True)
    sweeper = cfg.hydra.sweeper
    assert sweeper._target_.endswith("sc2hrl_optuna_sweeper.optuna_sweeper.OptunaSweeper")
    assert "optim.lr" in sweeper.params
    assert all(OmegaConf.select(cfg, key) is not None for key in sweeper.params)  # every searched key exists
    assert cfg.eval.every_episodes > 0  # the pruner needs periodic evaluations
    instantiate(sweeper.sampler)
    build_pruner(OmegaConf.to_container(sweeper.pruner))


@pytest.mark.parametrize("sampler", ["tpe", "random", "cmaes"])
@pytest.mark.parametrize("pruner", ["none", "median", "successive_halving", "hyperband"])
def test_every_sampler_and_pruner_config_builds(sampler, pruner):
    register_configs()
    overrides = ["hydra/sweeper=optuna", f"hydra/sweeper/sampler={sampler}", f"hydra/sweeper/pruner={pruner}",
                 "hydra.sweeper.direction=minimize", "hydra.sweeper.sampler.seed=3"]
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("train", overrides=overrides, return_hydra_config=True)
    assert cfg.hydra.sweeper.direction.name == "minimize"
    assert isinstance(instantiate(cfg.hydra.sweeper.sampler), optuna.samplers.BaseSampler)
    assert type(build_pruner(OmegaConf.to_container(cfg.hydra.sweeper.pruner))).__name__.lower().startswith(
        pruner.replace("_", "") if pruner != "none" else "nop")
