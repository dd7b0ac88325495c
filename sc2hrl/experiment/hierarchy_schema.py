"""Structured-config schemas of the hierarchical agent (``agent=hdrln``) and of ``distill.py``."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from omegaconf import MISSING

from sc2hrl.experiment.schemas import DQNAgentConfig


class SkillKind(str, Enum):
    array = "array"  # a DSN array: one trained run directory per skill
    distilled = "distilled"  # the heads of a distilled multi-skill network (a distill.py run)
    scripted = "scripted"  # scripted skills (straight to the objective)
    none = "none"  # no skills: the controller alone (a flat DQN over the primitives)


class Loss(str, Enum):
    kl = "kl"  # KL(softmax(q_T / tau) || softmax(q_S)), Rusu et al.'s best
    nll = "nll"  # negative log-likelihood of the teacher's argmax
    mse = "mse"  # squared error on the Q values


@dataclass
class SkillsConfig:
    kind: SkillKind = SkillKind.array
    runs: list[str] = field(default_factory=list)  # kind=array: trained minigame run directories
    student: str | None = None  # kind=distilled: a distill.py run directory (one skill per head)
    objectives: list[str] = field(default_factory=list)  # scripted: beacon|shards|enemies; else overrides
    # each skill's objective (default: from its map: MoveToBeacon beacon, CollectMineralShards shards,
    # DefeatRoaches enemies)
    checkpoint: str = "best"  # best (latest where a run has no best.pt) | latest | a file name
    max_steps: int = 40  # a skill ends after k = max_steps env steps if its objective is still on screen
    epsilon: float = 0.0  # skills act epsilon-greedily (0: greedy)
    function: str | None = None  # scripted skills' function; null: Attack_screen on enemies, else Move_screen


@dataclass
class PrimitivesConfig:
    directions: int = 4  # compass moves offered to the controller (0, 4 or 8)
    length: float = 8.0  # pixels per move
    function: str = "Attack_screen"  # attack-move: the army fights what it meets on the way


@dataclass
class HDRLNAgentConfig(DQNAgentConfig):
    """The HDRLN controller (a DQN over options, same hyperparameters) and its options."""

    skills: SkillsConfig = field(default_factory=SkillsConfig)
    primitives: PrimitivesConfig = field(default_factory=PrimitivesConfig)


@dataclass
class DistillSection:
    loss: Loss = Loss.kl
    tau: float = 0.01  # KL temperature of the teacher's softmax
    states_per_teacher: int = 20000  # teacher states collected per skill (epsilon below)
    collect_epsilon: float = 0.05  # the teachers act epsilon-greedily while their states are collected
    steps: int = 10000  # gradient steps (minibatches drawn per teacher in turn)
    batch_size: int = 128
    lr: float = 1.0e-3
    freeze_trunk: bool = False  # growing a student: train only the new heads (old heads stay exact)
    test_episodes: int = 20  # greedy test episodes per head and per teacher
    agreement_states: int = 2000  # held-out teacher states for the greedy-action agreement


@dataclass
class StudentConfig:
    kind: str = "fully_conv"  # fully_conv (a 1x1 conv head per skill) | mlp (a linear head per skill)
    channels: list[int] = field(default_factory=lambda: [16, 30])  # fully_conv trunk (3 heads: 0.32 of 3 teachers)
    kernels: list[int] = field(default_factory=lambda: [5, 3])
    hidden: list[int] = field(default_factory=lambda: [256])  # mlp trunk
    input_scale: float = 1.0


@dataclass
class DistillConfig:
    skills: list[str] = MISSING  # teacher run directories
    student: str | None = None  # grow this distill.py run by one head per new skill
    checkpoint: str = "best"  # teachers' checkpoint: best (latest where missing) | latest | a file name
    network: StudentConfig = field(default_factory=StudentConfig)
    distill: DistillSection = field(default_factory=DistillSection)
    seed: int = 0
    device: str = "auto"
    num_threads: int = 1
    progress: bool | None = None


def register_hierarchy_configs(cs) -> None:
    cs.store(group="agent", name="base_hdrln", node=HDRLNAgentConfig)
    cs.store(name="distill_schema", node=DistillConfig)
