"""Skills for the hierarchical agent, and frozen networks, loaded from run directories.

A trained minigame run is one skill of a DSN array (its own observation reduction, action space
and frozen Q network, all rebuilt from its saved config); a ``distill.py`` run gives one skill per
head of its student network. Only the parts of a run's env are used (no game starts, no replay is
allocated). :func:`build_skills` is the ``_target_`` of ``agent.skills`` (``agent=hdrln``).
On a toy problem (``geometry`` None) a skill is a trained toy run of the same problem, or a head
of a student distilled from toy teachers, acting on the env's observation vector.
"""

from __future__ import annotations

from pathlib import Path

import torch
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from sc2hrl.agents.skills import PolicySkill, ScriptedSkill, Skill, VectorPolicySkill
from sc2hrl.config.errors import ConfigError
from sc2hrl.config.run_config import load_run_config
from sc2hrl.envs import channels as ch
from sc2hrl.envs.maps import MINIGAMES
from sc2hrl.envs.masks import ArmyCellMask, OwnCellMask
from sc2hrl.envs.objectives import OBJECTIVES
from sc2hrl.networks.multihead import PRIMITIVE, MultiHeadNet
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.wiring.envs import build_env


def minigame_parts(cfg: DictConfig, what: str = "a skill"):
    """The MinigameEnv of a run config, built lazily: its observation and action parts, no game (a run
    with ``action_space.per_unit=true`` too: a skill that commands the unit in turn alone, whose network
    reads the turn channels of :func:`turn_marks` after the observation)."""
    if "map_name" not in cfg.env:
        raise ConfigError(f"{what} must be a minigame run (its env has no map_name)")
    seen = [n for n in ch.names(cfg.env.get("channels")) if n not in ch.TURN]
    if seen:
        # a skill acts on its observation part (and the turn planes of its info) alone
        raise ConfigError(f"{what} cannot be a run with env.channels {seen} (its network reads planes "
                          "that a skill's observation does not have; only the turn channels are computed "
                          "from a skill's info)")
    return build_env(cfg).unwrapped


def turn_marks(cfg: DictConfig, base) -> ch.TurnMarks | None:
    """The turn planes of a run trained with a turn channel (``env.channels=[turn]`` or
    ``turn_distance``, with ``action_space.per_unit=true``) over its parts ``base``: what its network
    reads after its observation; None for any other run."""
    for entry in cfg.env.get("channels") or ():
        name, options = ch.spec(OmegaConf.to_container(entry) if OmegaConf.is_config(entry) else entry)
        if name in ch.TURN:
            return ch.TurnMarks(base, ch.CHANNELS[name].kind, options.get("reach"))
    return None


def load_q_network(run: str | Path, which: str = "best", device: str | torch.device = "cpu",
                   minigame: bool = True):
    """(run config, its env's parts, its frozen online Q network in eval mode) of a DQN run.
    ``minigame=False`` also takes a toy-problem or gymnasium run (a distillation teacher): its
    env is then built for its spaces only. A per-unit run's network reads the turn channels
    (:func:`turn_marks`) after its observation."""
    run_dir, cfg = load_run_config(run)
    if "agent" not in cfg:  # a distill.py run: its student's heads are used through agent.skills.student
        raise ConfigError(f"{run_dir} is a distillation run (no agent); a skill or teacher is a trained DQN run "
                          "(a student's heads: agent.skills.kind=distilled agent.skills.student=<it>)")
    if "skills" in cfg.agent:
        raise ConfigError(f"{run_dir} is a hierarchical run; a skill must be a flat DQN run")
    if "policy" not in cfg.agent:
        raise ConfigError(f"{run_dir} is not a DQN run (agent {cfg.agent._target_}): a skill or teacher is a Q network")
    base = minigame_parts(cfg) if minigame or "map_name" in cfg.env else build_env(cfg)
    shape = list(base.observation_space.shape)
    if (marks := turn_marks(cfg, base)) is not None:
        shape[0] += marks.n
    network = instantiate(cfg.network, in_shape=shape, n_actions=int(base.action_space.n))
    state = ckpt.load(ckpt.resolve(run_dir, which, best_falls_back=True), map_location=device)["agent"]
    try:
        network.load_state_dict(state["policy"]["network"])
    except (KeyError, RuntimeError) as e:
        raise ConfigError(f"{run_dir}: its checkpoint does not fit the network of its config ({e})") from e
    network.to(device).eval().requires_grad_(False)
    return cfg, base, network


def run_action_mask(cfg: DictConfig, base) -> ArmyCellMask | None:
    """The allowed actions of a minigame run trained with ``action_space.mask_own_cell=true`` or
    ``mask_off_objective=true`` (the army commanded as one: no cell of its own units, only cells of the
    objective, ``ArmyCellMask``) as a function of the observations of its parts ``base``, so that it
    acts as a skill, a teacher or a distilled head as it did in training; None for any other run."""
    if "map_name" not in cfg.env:
        return None
    own, objective = (bool(OmegaConf.select(cfg, f"action_space.{k}", default=False))
                      for k in ("mask_own_cell", "mask_off_objective"))
    if (marks := turn_marks(cfg, base)) is not None:  # per unit: the cells of the unit in turn, its first plane
        return OwnCellMask(marks, base.actions, base.observation_space.shape[0]) if own else None
    return ArmyCellMask(base.observation, base.actions, own, objective) if own or objective else None


def masked_q(q_values, mask):
    """``q_values`` with the actions ``mask`` forbids at -inf, for acting greedily (``mask`` None: itself)."""
    if mask is None:
        return q_values
    return lambda x: q_values(x).masked_fill(~mask(x), float("-inf"))


def load_student(run: str | Path, device: str | torch.device = "cpu") -> tuple[MultiHeadNet, dict]:
    """The student network of a distill.py run and its checkpoint (``heads``: teacher configs)."""
    state = ckpt.load(ckpt.resolve(Path(run).expanduser(), "student"), map_location=device)
    net = MultiHeadNet(**state["spec"]).to(device)
    net.load_state_dict(state["network"])
    return net.eval(), state


def _objective(cfg: DictConfig, override: str | None) -> str:
    if override:
        return override
    name = str(cfg.env.map_name)
    objective = MINIGAMES[name].objective if name in MINIGAMES else None
    if objective is None:
        raise ConfigError(f"cannot tell the objective of a {name} skill: set agent.skills.objectives")
    return objective


def _check_geometry(base, geometry, where: str) -> None:
    if base.geometry.size != geometry.size:
        raise ConfigError(f"{where} was trained at screen_size {base.geometry.size}, this env has {geometry.size}")


def _check_toy(cfg: DictConfig, base, toy: tuple, where: str) -> None:
    """A toy skill must see the env's observations and act in its actions (``toy``: shape, n)."""
    if "map_name" in cfg.env:
        raise ConfigError(f"{where} is a minigame run: the skills of a toy problem are toy-problem runs")
    got = (tuple(base.observation_space.shape), int(base.action_space.n))
    if got != toy:
        raise ConfigError(f"{where} observes {list(got[0])} with {got[1]} actions, this env {list(toy[0])} with "
                          f"{toy[1]}: a toy skill must be trained on the same problem")


def array_skills(runs, objectives, checkpoint, max_steps, epsilon, geometry, device, seed,
                 toy: tuple | None = None) -> list[Skill]:
    """A DSN array: one frozen DQN per run directory (``toy``: (obs shape, n actions, env id) of a toy env)."""
    if not runs:
        raise ConfigError("agent.skills.kind=array needs agent.skills.runs=[<run dir>,...]")
    skills: list[Skill] = []
    for i, run in enumerate(runs):
        if toy is not None:
            cfg, base, network = load_q_network(run, checkpoint, device, minigame=False)
            _check_toy(cfg, base, toy[:2], f"skill {run}")
            skills.append(VectorPolicySkill(f"{Path(str(run)).name}_{i}", network, toy[1], max_steps, epsilon,
                                            device, seed + i))
            continue
        cfg, base, network = load_q_network(run, checkpoint, device)
        _check_geometry(base, geometry, f"skill {run}")
        objective = _objective(cfg, objectives[i] if i < len(objectives) else None)
        q_values = masked_q(network, run_action_mask(cfg, base))  # as it acted in training
        skills.append(PolicySkill(objective, base.observation, base.actions, q_values, objective, max_steps,
                                  epsilon, device, seed + i, marks=turn_marks(cfg, base)))
    return skills


def distilled_skills(student, objectives, max_steps, epsilon, geometry, device, seed,
                     toy: tuple | None = None, primitive_head: bool = False) -> list[Skill]:
    """One skill per head of the distilled student of a distill.py run (``toy``: of a toy env, only
    the heads of its problem; a toy student's shorter vectors are zero-padded by the student); with
    ``primitive_head`` one more, last: the student's primitive-action head (the 2019 report's),
    acting for one step at a time on the observation and actions its first head's teacher had."""
    if not student:
        raise ConfigError("agent.skills.kind=distilled needs agent.skills.student=<distill.py run dir>")
    net, state = load_student(student, device)
    net.requires_grad_(False)
    if primitive_head and net.primitive is None:
        raise ConfigError(f"agent.skills.primitive_head=true: student {student} has no primitive-action head "
                          "(distil it with distill.primitive_head=true)")
    skills: list[Skill] = []
    first = None  # (config, parts) of the first minigame head
    for i, head in enumerate(state["heads"]):
        cfg = OmegaConf.create(head["config"])
        if toy is not None:
            if "map_name" in cfg.env or str(cfg.env.get("id")) != toy[2]:
                continue  # a head of another problem: its observations mean something else
            skills.append(VectorPolicySkill(f"head{i}", lambda x, h=i: net(x, h), toy[1], max_steps, epsilon,
                                            device, seed + i))
            continue
        base = minigame_parts(cfg)
        first = first or (cfg, base)  # the primitive head acts through its first teacher's parts
        _check_geometry(base, geometry, f"head {i} of {student}")
        objective = _objective(cfg, objectives[i] if i < len(objectives) else None)
        q_values = masked_q(lambda x, h=i: net(x, h), run_action_mask(cfg, base))  # as its teacher acted
        skills.append(PolicySkill(f"{objective}_head{i}", base.observation, base.actions, q_values, objective,
                                  max_steps, epsilon, device, seed + i, marks=turn_marks(cfg, base)))
    if primitive_head:  # one step per choice: the controller picks a primitive action through it each time
        n, q_values = len(state["heads"]), (lambda x: net(x, PRIMITIVE))
        if toy is not None:
            skills.append(VectorPolicySkill("primitive_head", q_values, toy[1], 1, epsilon, device, seed + n))
        else:
            cfg, base = first
            skills.append(PolicySkill("primitive_head", base.observation, base.actions, q_values, None, 1, epsilon,
                                      device, seed + n, marks=turn_marks(cfg, base)))
    return skills


def build_skills(kind: str = "array", runs=(), student: str | None = None, objectives=(), checkpoint: str = "best",
                 max_steps: int = 40, epsilon: float = 0.0, function: str | None = None, primitive_head: bool = False,
                 *, geometry, device: str | torch.device = "cpu", seed: int = 0,
                 toy: tuple | None = None) -> list[Skill]:
    """The skills of ``agent.skills`` (``kind``: ``array`` of run directories, ``distilled`` heads of
    a student, ``scripted`` objectives, ``none``) for an env of this screen ``geometry``; on a toy
    problem ``geometry`` is None and ``toy`` is (observation shape, number of actions, env id)."""
    kind = str(getattr(kind, "value", kind))
    runs, objectives = list(runs), list(objectives)
    toy = None if toy is None else (tuple(int(v) for v in toy[0]), int(toy[1]), str(toy[2]))
    if primitive_head and kind != "distilled":
        raise ConfigError(f"agent.skills.primitive_head=true needs agent.skills.kind=distilled (a student's head), "
                          f"got kind={kind}")
    if kind == "array":
        return array_skills(runs, objectives, checkpoint, max_steps, epsilon, geometry, device, seed, toy)
    if kind == "distilled":
        skills = distilled_skills(student, objectives, max_steps, epsilon, geometry, device, seed, toy, primitive_head)
        if toy is not None and not skills:
            raise ConfigError(f"student {student} has no head for {toy[2]}: distil a teacher of that problem")
        return skills
    if toy is not None and kind == "scripted":
        raise ConfigError("agent.skills.kind=scripted needs a minigame (its skills go to objectives on screen)")
    if kind == "scripted":
        return [ScriptedSkill(o, max_steps, function, geometry) for o in (objectives or OBJECTIVES)]
    if kind == "none":
        return []
    raise ConfigError(f"agent.skills.kind: unknown {kind!r} (array, distilled, scripted, none)")
