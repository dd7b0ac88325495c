"""Build the hierarchical agent's skills and controller from config (``agent=hdrln``).

Skills come from run directories: a trained minigame run is one skill of a DSN array (its own
observation reduction, action space and frozen Q network, all rebuilt from its saved config);
a ``distill.py`` run gives one skill per head of its student network. Only the parts of a run's
env are used (no game starts, no replay is allocated).
"""

from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import torch
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from sc2hrl.agents.hdrln import HDRLNAgent
from sc2hrl.agents.skills import PolicySkill, PrimitiveSkill, ScriptedSkill, Skill
from sc2hrl.envs.action_spaces import CompassActions
from sc2hrl.envs.objectives import MAP_OBJECTIVES, OBJECTIVES
from sc2hrl.experiment import checkpoint as ckpt
from sc2hrl.experiment.builders import _value, build_dqn_agent, build_env
from sc2hrl.experiment.run_dir import load_run_config
from sc2hrl.experiment.validate import ConfigError
from sc2hrl.networks.multihead import MultiHeadNet

COMPASS_NAMES = ("up", "right", "down", "left", "up_right", "down_right", "down_left", "up_left")
STUDENT = "student.pt"


def checkpoint_path(run_dir: Path, which: str) -> Path:
    """``best`` (falling back to ``latest`` where a run has no best.pt), ``latest`` or a file name."""
    directory = run_dir / "checkpoints"
    names = {"best": [ckpt.BEST, ckpt.LATEST], "latest": [ckpt.LATEST]}.get(which, [which])
    for name in names:
        if (directory / name).is_file():
            return directory / name
    raise FileNotFoundError(f"no checkpoint {which!r} in {directory}")


def minigame_parts(cfg: DictConfig):
    """The MinigameEnv of a run config, built lazily: its observation and action parts, no game."""
    if "map_name" not in cfg.env:
        raise ConfigError("a skill must be a minigame run (its env has no map_name)")
    return build_env(cfg).unwrapped


def load_q_network(run: str | Path, which: str = "best", device: str | torch.device = "cpu"):
    """(run config, its env's parts, its frozen online Q network in eval mode) of a DQN run."""
    run_dir, cfg = load_run_config(run)
    if "skills" in cfg.agent:
        raise ConfigError(f"{run_dir} is a hierarchical run; a skill must be a flat DQN run")
    base = minigame_parts(cfg)
    network = instantiate(cfg.network, in_shape=list(base.observation_space.shape), n_actions=int(base.action_space.n))
    state = ckpt.load(checkpoint_path(run_dir, which), map_location=device)["agent"]
    network.load_state_dict(state["policy"]["network"])
    network.to(device).eval().requires_grad_(False)
    return cfg, base, network


def _objective(cfg: DictConfig, override: str | None) -> str:
    if override:
        return override
    name = str(cfg.env.map_name)
    if name not in MAP_OBJECTIVES:
        raise ConfigError(f"cannot tell the objective of a {name} skill: set agent.skills.objectives")
    return MAP_OBJECTIVES[name]


def _check_geometry(base, geometry, where: str) -> None:
    if base.geometry.size != geometry.size:
        raise ConfigError(f"{where} was trained at screen_size {base.geometry.size}, this env has {geometry.size}")


def array_skills(s: DictConfig, geometry, device, seed: int) -> list[Skill]:
    """A DSN array: one frozen DQN per run directory of ``agent.skills.runs``."""
    if not s.runs:
        raise ConfigError("agent.skills.kind=array needs agent.skills.runs=[<run dir>,...]")
    skills = []
    for i, run in enumerate(s.runs):
        cfg, base, network = load_q_network(run, s.checkpoint, device)
        _check_geometry(base, geometry, f"skill {run}")
        objective = _objective(cfg, s.objectives[i] if i < len(s.objectives) else None)
        skills.append(PolicySkill(objective, base.observation, base.actions, network, objective, s.max_steps,
                                  s.epsilon, device, seed + i))
    return skills


def load_student(run: str | Path, device: str | torch.device = "cpu") -> tuple[MultiHeadNet, dict]:
    """The student network of a distill.py run and its checkpoint (``heads``: teacher configs)."""
    run_dir = Path(run).expanduser()
    path = run_dir / "checkpoints" / STUDENT
    if not path.is_file():
        raise FileNotFoundError(f"{run_dir} is not a distill.py run (no checkpoints/{STUDENT})")
    state = ckpt.load(path, map_location=device)
    net = MultiHeadNet(**state["spec"]).to(device)
    net.load_state_dict(state["network"])
    return net.eval(), state


def distilled_skills(s: DictConfig, geometry, device, seed: int) -> list[Skill]:
    """One skill per head of the distilled student of ``agent.skills.student``."""
    if not s.student:
        raise ConfigError("agent.skills.kind=distilled needs agent.skills.student=<distill.py run dir>")
    net, state = load_student(s.student, device)
    net.requires_grad_(False)
    skills = []
    for i, head in enumerate(state["heads"]):
        cfg = OmegaConf.create(head["config"])
        base = minigame_parts(cfg)
        _check_geometry(base, geometry, f"head {i} of {s.student}")
        objective = _objective(cfg, s.objectives[i] if i < len(s.objectives) else None)
        skills.append(PolicySkill(f"{objective}_head{i}", base.observation, base.actions,
                                  lambda x, h=i: net(x, h), objective, s.max_steps, s.epsilon, device, seed + i))
    return skills


def scripted_skills(s: DictConfig, geometry) -> list[Skill]:
    """One scripted skill per objective of ``agent.skills.objectives`` (default: all three)."""
    return [ScriptedSkill(o, s.max_steps, s.function, geometry) for o in (s.objectives or OBJECTIVES)]


def primitive_options(p: DictConfig, geometry) -> list[Skill]:
    """``agent.primitives.directions`` compass moves as one-step options."""
    if p.directions == 0:
        return []
    part = CompassActions(p.length, p.function, p.directions).bind(geometry)
    return [PrimitiveSkill(part, i, f"move_{COMPASS_NAMES[i]}") for i in range(part.n)]


def build_options(cfg: DictConfig, geometry, device) -> list[Skill]:
    """The controller's options: the primitives, then the skills of ``agent.skills.kind``."""
    s = cfg.agent.skills
    kind = _value(s.kind)
    skills = {"array": lambda: array_skills(s, geometry, device, cfg.seed),
              "distilled": lambda: distilled_skills(s, geometry, device, cfg.seed),
              "scripted": lambda: scripted_skills(s, geometry), "none": lambda: []}[kind]()
    options = primitive_options(cfg.agent.primitives, geometry) + skills
    if not options:
        raise ConfigError("agent=hdrln has no options: set agent.primitives.directions or agent.skills")
    return options


def build_hdrln_agent(cfg: DictConfig, env: gym.Env, device: torch.device) -> HDRLNAgent:
    """Options from config, a DQN controller over them (same hyperparameters as agent=dqn)."""
    if hasattr(env, "envs"):
        single = env.envs[0]
    elif isinstance(env, gym.vector.VectorEnv):
        raise ConfigError("agent=hdrln needs env.batched=false (its options read each env's screen)")
    else:
        single = env
    base = single.unwrapped
    if not hasattr(base, "geometry"):
        raise ConfigError(f"agent=hdrln needs a minigame env (env=complex_domain, ...), got {type(base).__name__}")
    if not getattr(base, "info_screen", False):
        raise ConfigError("agent=hdrln needs env.info_screen=true (its skills read the raw screen from each info)")
    options = build_options(cfg, base.geometry, device)
    n = int(getattr(env, "num_envs", 1))
    obs_shape = tuple(getattr(env, "single_observation_space", env.observation_space).shape)
    controller = build_dqn_agent(cfg, obs_shape, len(options), device, num_envs=n)
    return HDRLNAgent(controller, options, base.actions, num_envs=n)
