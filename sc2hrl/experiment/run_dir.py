"""Run directories: find them, reload their composed config, resume into them."""

from __future__ import annotations

from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from sc2hrl.experiment.validate import ConfigError


def load_run_config(run: str | Path) -> tuple[Path, DictConfig]:
    """The run directory and its saved ``.hydra/config.yaml`` (one-line errors otherwise)."""
    run_dir = Path(run).expanduser()
    if not run_dir.is_dir():
        raise ConfigError(f"run: {run_dir} is not a directory")
    path = run_dir / ".hydra" / "config.yaml"
    if not path.is_file():
        raise ConfigError(f"run: {run_dir} is not a run directory (no .hydra/config.yaml)")
    cfg = upgrade(OmegaConf.load(path))
    OmegaConf.set_struct(cfg, True)
    return run_dir, cfg


def upgrade(cfg: DictConfig) -> DictConfig:
    """Fill keys added to the schemas since the run was made with their defaults, so older run
    directories still evaluate and resume (their own values always win)."""
    from sc2hrl.experiment.schemas import DQNAgentConfig, EvalSection, TrainSection

    for key, schema in (("train", TrainSection), ("eval", EvalSection)):
        if key in cfg:
            cfg[key] = OmegaConf.merge(OmegaConf.structured(schema), cfg[key])
    if "agent" in cfg and "_target_" not in cfg.agent and set(cfg.agent) <= set(DQNAgentConfig.__dataclass_fields__):
        cfg.agent = OmegaConf.merge(OmegaConf.structured(DQNAgentConfig), cfg.agent)
    return cfg


def resume_config(cfg: DictConfig) -> tuple[Path, DictConfig]:
    """For ``resume=<run>``: the run's saved config with this command's ``key=value`` overrides.

    Only values can change on resume (``train.episodes=600``); switching a group would not be
    the same run and is refused.
    """
    run_dir, saved = load_run_config(cfg.resume)
    hydra_cfg = HydraConfig.get()
    groups = set(hydra_cfg.runtime.choices)  # env, agent, experiment, hydra/sweeper, ...
    for override in hydra_cfg.overrides.task:
        key, _, value = override.partition("=")
        key = key.lstrip("+~")
        if key == "resume":
            continue
        if key in groups:
            raise ConfigError(f"resume: cannot switch config group {key!r} of an existing run")
        OmegaConf.update(saved, key, OmegaConf.select(cfg, key), merge=False)
    saved.resume = str(run_dir)
    OmegaConf.save(saved, run_dir / ".hydra" / "config.yaml")
    return run_dir, saved
