"""Run directories: reload their composed config (upgrading older layouts), resume into them."""

from __future__ import annotations

import json
import os
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from sc2hrl.config.errors import ConfigError
from sc2hrl.config.schemas import EvalSection, TrainSection

# _target_s of modules that moved since older run directories were written
MOVED_TARGETS = {"sc2hrl.envs.wrappers.identity": "sc2hrl.envs.parts.identity",
                 "sc2hrl.build.": "sc2hrl.wiring."}
# the flat agent keys of run directories written before agents were _target_ trees
FLAT_POLICY = ("gamma", "loss", "double_dqn", "grad_clip")
FLAT_SCHEDULE = {"eps_start": "start", "eps_end": "end", "eps_decay": "decay"}
FLAT_REPLAY = {"replay_capacity": "capacity", "replay_dtype": "obs_dtype"}


# the action-space options that moved out of the classes' module, and their observation-channel keys
# that became env.channels (in the order the old options stacked them)
MOVED_OPTIONS = {"sc2hrl.envs.action_spaces.compass": "sc2hrl.envs.options.compass",
                 "sc2hrl.envs.action_spaces.grid": "sc2hrl.envs.options.grid",
                 "sc2hrl.envs.action_spaces.screen": "sc2hrl.envs.options.screen",
                 "sc2hrl.envs.target_actions.targets": "sc2hrl.envs.options.targets"}
CHANNEL_KEYS = ("order_channel", "turn_channels", "turn_reach", "weapon_channel", "target_channel")

RESUME_GLOB = "resume_*.yaml"


def _is_run(path) -> bool:
    return path is not None and (Path(str(path)) / ".hydra" / "config.yaml").is_file()


def register_resolvers() -> None:
    """The resolvers ``conf/*.yaml`` use so that Hydra never overwrites a run's saved config:

    - ``${sc2hrl.run_dir:${resume},<default>}``: a resume runs in the resumed directory;
    - ``${sc2hrl.hydra_subdir:${resume},${hydra.run.dir}}``: Hydra's ``.hydra/`` files are written
      only into a directory that holds no run yet (a resume records its overrides itself,
      ``.hydra/resume_<n>.yaml``, once they passed validation);
    - ``${sc2hrl.eval_dir:${run},<subdir>}``: evaluate.py's own files go under the run it tests
      (nowhere when ``run`` is no run directory: it fails with one line and leaves nothing).
    - ``${sc2hrl.sum:a,b,...}``: the integer sum (booleans count 1), e.g. a grid's Q values that are
      no cell, its no-op and its retreat.
    """
    def run_dir(resume, default):
        return str(resume) if resume else default

    def hydra_subdir(resume, directory):
        if resume or _is_run(directory) or (Path(str(directory)) / "checkpoints").exists():
            return None
        return ".hydra"

    def eval_dir(run, subdir):
        return str(Path(str(run)) / subdir) if _is_run(run) else "."

    def eval_subdir(run):
        return ".hydra" if _is_run(run) else None

    def total(*values):
        return sum(int(v) for v in values)

    for name, fn in (("sc2hrl.run_dir", run_dir), ("sc2hrl.hydra_subdir", hydra_subdir),
                     ("sc2hrl.eval_dir", eval_dir), ("sc2hrl.eval_subdir", eval_subdir), ("sc2hrl.sum", total)):
        OmegaConf.register_new_resolver(name, fn, replace=True)


def load_run_config(run: str | Path, key: str = "run") -> tuple[Path, DictConfig]:
    """The run directory and its saved ``.hydra/config.yaml`` with the overrides of its resumes
    (``.hydra/resume_<n>.yaml``, in order) applied; one-line errors otherwise."""
    register_resolvers()  # a saved config may name them (agent=grid's extra_actions: sc2hrl.sum)
    run_dir = Path(run).expanduser()
    if not run_dir.is_dir():
        raise ConfigError(f"{key}: {run_dir} is not a directory")
    path = run_dir / ".hydra" / "config.yaml"
    if not path.is_file():
        raise ConfigError(f"{key}: {run_dir} is not a run directory (no .hydra/config.yaml)")
    text = path.read_text()
    for old, new in MOVED_TARGETS.items():
        text = text.replace(old, new)
    try:
        cfg = OmegaConf.create(text)
        if not isinstance(cfg, DictConfig):
            raise ValueError("not a mapping")
        cfg = upgrade(cfg)
        for resume in sorted(path.parent.glob(RESUME_GLOB), key=lambda p: int(p.stem.split("_")[1])):
            for key, value in (OmegaConf.load(resume).get("values") or {}).items():
                OmegaConf.update(cfg, key, value, merge=False, force_add=True)
    except Exception as e:  # yaml or omegaconf errors of a damaged file
        raise ConfigError(f"{key}: cannot read {path}: {type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}") from e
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
        agent["skills"] = {"_target_": "sc2hrl.wiring.skills.build_skills", "_partial_": True, **agent["skills"]}
    OmegaConf.set_struct(cfg, False)
    cfg.agent, cfg.schedule, cfg.replay = agent, schedule, replay


def _upgrade_channels(cfg: DictConfig) -> None:
    """``action_space.order_channel`` / ``per_unit``'s ``turn_channels`` and ``turn_reach`` /
    ``weapon_channel`` / ``target_channel`` as today's ``env.channels`` list, and the options'
    ``_target_`` in ``sc2hrl.envs.options``."""
    a = cfg.action_space
    if a.get("_target_") in MOVED_OPTIONS:
        a._target_ = MOVED_OPTIONS[a._target_]
    flags = {k: a[k] for k in CHANNEL_KEYS if k in a}
    if not flags or "env" not in cfg or "channels" in cfg.env:
        return
    channels: list = ["order"] if flags.get("order_channel") else []
    if a.get("per_unit", False):
        kind, reach = flags.get("turn_channels", "mark"), flags.get("turn_reach")
        if kind == "mark":
            channels.append("turn")
        else:
            channels.append("turn_distance" if reach is None else {"name": "turn_distance", "reach": reach})
    channels += [name for key, name in (("weapon_channel", "weapon"), ("target_channel", "target")) if flags.get(key)]
    OmegaConf.set_struct(cfg, False)
    for key in flags:
        del a[key]
    cfg.env.channels = channels


def upgrade(cfg: DictConfig) -> DictConfig:
    """Fill keys added to the schemas since the run was made with their defaults, and convert older
    layouts, so older run directories still evaluate and resume (their own values always win)."""
    if "agent" in cfg and "_target_" not in cfg.agent:
        _upgrade_flat_agent(cfg)
    if "action_space" in cfg and cfg.action_space is not None:
        _upgrade_channels(cfg)
    for key, schema in (("train", TrainSection), ("eval", EvalSection)):
        if key in cfg:
            cfg[key] = OmegaConf.merge(OmegaConf.structured(schema), cfg[key])
    return cfg


def resume_config(cfg: DictConfig) -> tuple[Path, DictConfig, dict]:
    """For ``resume=<run>``: the run's config with this command's ``key=value`` overrides, and those
    overrides as ``{key: value}`` (to :func:`record_resume` once the run starts; nothing is written
    here, so a refused resume leaves the run as it was).

    Only values can change on resume (``train.episodes=600``); switching a group would not be
    the same run and is refused.
    """
    run_dir, saved = load_run_config(cfg.resume, key="resume")
    hydra_cfg = HydraConfig.get()
    groups = set(hydra_cfg.runtime.choices)  # env, agent, experiment, hydra/sweeper, ...
    base = _resume_base()  # the run's own overrides, composed first (resume_argv)
    changes = {}
    for override in hydra_cfg.overrides.task[len(base):]:
        key = override.partition("=")[0].lstrip("+~")
        if key == "resume" or key.startswith("hydra."):
            continue
        if key in groups:
            if override in base:  # the run's own choice, named again
                continue
            raise ConfigError(f"resume: cannot switch config group {key!r} of an existing run")
        value = OmegaConf.select(cfg, key)
        changes[key] = OmegaConf.to_container(value, resolve=True) if OmegaConf.is_config(value) else value
        OmegaConf.update(saved, key, value, merge=False)
    saved.resume = str(run_dir)
    return run_dir, saved, changes


RESUME_BASE = "SC2HRL_RESUME_BASE"  # the overrides resume_argv put first (their count and text)


def resume_argv(argv: list[str]) -> list[str]:
    """For ``train.py resume=<run> key=value ...``: the run's own overrides (``.hydra/overrides.yaml``:
    its groups and values, Hydra's settings left out) put before the command's, so that the command's
    keys compose against the run's config (a PPO run's ``agent.entropy_coef``, a minigame's ``env.*``)
    and not the default one. :func:`resume_config` then takes only the command's own overrides as
    changes. Other command lines are returned as they are."""
    resume = next((a.partition("=")[2] for a in argv[1:] if a.startswith("resume=")), None)
    if not resume or "-m" in argv or "--multirun" in argv:
        return argv
    path = Path(resume).expanduser() / ".hydra" / "overrides.yaml"
    try:
        saved = OmegaConf.to_container(OmegaConf.load(path)) if path.is_file() else []
    except Exception:  # noqa: BLE001 - a damaged file: load_run_config names it later
        saved = []
    base = [str(o) for o in (saved or []) if not str(o).startswith(("hydra.", "resume=", "hydra/"))]
    os.environ[RESUME_BASE] = json.dumps(base)
    return [argv[0], *base, *argv[1:]]


def _resume_base() -> list[str]:
    return json.loads(os.environ.get(RESUME_BASE, "[]"))


def record_resume(run_dir: Path, changes: dict) -> Path:
    """Write ``.hydra/resume_<n>.yaml`` (the n-th resume's overrides) beside the run's untouched
    ``config.yaml``; :func:`load_run_config` applies them in order."""
    hydra_dir = Path(run_dir) / ".hydra"
    n = 1 + max((int(p.stem.split("_")[1]) for p in hydra_dir.glob(RESUME_GLOB)), default=0)
    path = hydra_dir / f"resume_{n}.yaml"
    OmegaConf.save(OmegaConf.create({"values": changes}), path)
    return path


def check_output_dir(argv: list[str], key: str = "resume") -> None:
    """Before Hydra starts: the directory this command will write into must be creatable and writable
    (Hydra would fail with a traceback). It is ``hydra.run.dir`` (``hydra.sweep.dir`` with ``-m``)
    where given, else the run named by ``key`` (``resume=`` for train.py: it runs in the resumed
    directory; ``run=`` for evaluate.py: it writes under ``<run>/evaluations``). One line, exit 2."""
    values = dict(a.split("=", 1) for a in argv[1:] if "=" in a and not a.startswith("-"))
    multirun = "-m" in argv or "--multirun" in argv
    target = values.get("hydra.sweep.dir" if multirun else "hydra.run.dir")
    name = "hydra.sweep.dir" if multirun else "hydra.run.dir"
    if target is None and values.get(key):
        run = Path(values[key]).expanduser()
        if not run.is_dir():
            return  # not a run: the entry point says so itself
        target, name = str(run / "evaluations") if key == "run" else str(run), key
    if target is None or "${" in target:
        return
    error = _unwritable(Path(target).expanduser().absolute())
    if error:
        import sys

        print(f"error: {name}: {error}", file=sys.stderr)
        sys.exit(2)


def _unwritable(path: Path) -> str | None:
    """Why ``path`` cannot be made or written into, or None (a directory created to try is removed)."""
    existing = path
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        return f"{existing} is a file, not a directory"
    made = []
    try:
        for part in reversed([path, *path.parents]):
            if not part.exists():
                part.mkdir()
                made.append(part)
        probe = path / ".sc2hrl_write_test"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as e:
        return f"cannot write into {path}: {e.strerror or e}"
    finally:
        for part in reversed(made):
            try:
                part.rmdir()
            except OSError:
                pass
    return None
