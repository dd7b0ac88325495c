"""Run directories: reload their composed config (upgrading older layouts), resume into them."""

from __future__ import annotations

from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from sc2hrl.config.validate import ConfigError

# _target_s of modules that moved since older run directories were written
MOVED_TARGETS = {"sc2hrl.envs.wrappers.identity": "sc2hrl.envs.parts.identity"}
# the flat agent keys of run directories written before agents were _target_ trees
FLAT_POLICY = ("gamma", "loss", "double_dqn", "grad_clip")
FLAT_SCHEDULE = {"eps_start": "start", "eps_end": "end", "eps_decay": "decay"}
FLAT_REPLAY = {"replay_capacity": "capacity", "replay_dtype": "obs_dtype"}


def load_run_config(run: str | Path) -> tuple[Path, DictConfig]:
    """The run directory and its saved ``.hydra/config.yaml`` (one-line errors otherwise)."""
    run_dir = Path(run).expanduser()
    if not run_dir.is_dir():
        raise ConfigError(f"run: {run_dir} is not a directory")
    path = run_dir / ".hydra" / "config.yaml"
    if not path.is_file():
        raise ConfigError(f"run: {run_dir} is not a run directory (no .hydra/config.yaml)")
    text = path.read_text()
    for old, new in MOVED_TARGETS.items():
        text = text.replace(old, new)
    try:
        cfg = OmegaConf.create(text)
        if not isinstance(cfg, DictConfig):
            raise ValueError("not a mapping")
        cfg = upgrade(cfg)
    except Exception as e:  # yaml or omegaconf errors of a damaged file
        raise ConfigError(f"run: cannot read {path}: {type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}") from e
    OmegaConf.set_struct(cfg, True)
    return run_dir, cfg


def _upgrade_flat_agent(cfg: DictConfig) -> None:
    """An agent node of flat keys (``agent.gamma``, ``agent.eps_decay``, ``agent.replay_capacity``)
    as today's tree: ``agent.policy``, the ``schedule`` and ``replay`` groups."""
    a = OmegaConf.to_container(cfg.agent)
    hdrln = "skills" in a
    agent = {"_target_": "sc2hrl.agents.hdrln.HDRLNAgent.from_spec" if hdrln else "sc2hrl.agents.dqn.DQNAgent.from_spec",
             "policy": {"_target_": "sc2hrl.learning.dqn.DQNPolicy", "_partial_": True}}
    linear = a.pop("eps_schedule", "exponential") == "linear"
    schedule = {"_target_": f"sc2hrl.learning.schedules.{'Linear' if linear else 'Exponential'}Epsilon"}
    frames = a.pop("replay_frames", False)
    replay = {"_target_": "sc2hrl.learning." + ("frame_replay.FrameReplayBuffer" if frames else "replay.ReplayBuffer"),
              "_partial_": True}
    for key, value in a.items():
        if key in FLAT_POLICY:
            agent["policy"][key] = value
        elif key in FLAT_SCHEDULE:
            schedule[FLAT_SCHEDULE[key]] = value
        elif key in FLAT_REPLAY:
            replay[FLAT_REPLAY[key]] = value
        else:
            agent[key] = value
    if hdrln:
        agent["skills"] = {"_target_": "sc2hrl.build.skills.build_skills", "_partial_": True, **agent["skills"]}
    OmegaConf.set_struct(cfg, False)
    cfg.agent, cfg.schedule, cfg.replay = agent, schedule, replay


def upgrade(cfg: DictConfig) -> DictConfig:
    """Fill keys added to the schemas since the run was made with their defaults, and convert older
    layouts, so older run directories still evaluate and resume (their own values always win)."""
    from sc2hrl.config.schemas import EvalSection, TrainSection

    if "agent" in cfg and "_target_" not in cfg.agent:
        _upgrade_flat_agent(cfg)
    for key, schema in (("train", TrainSection), ("eval", EvalSection)):
        if key in cfg:
            cfg[key] = OmegaConf.merge(OmegaConf.structured(schema), cfg[key])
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
