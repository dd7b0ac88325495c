"""Structured-config schema of ``distill.py`` (``conf/distill.yaml``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from omegaconf import MISSING

from sc2hrl.config.schemas import EngineKernel


class DistillLoss(str, Enum):
    kl = "kl"  # KL(softmax(q_T / tau) || softmax(q_S)), Rusu et al.'s best
    nll = "nll"  # negative log-likelihood of the teacher's argmax
    mse = "mse"  # squared error on the Q values
    softmax_mse = "softmax_mse"  # the 2019 report's || softmax(q_T / tau) - q_S ||^2


@dataclass
class DistillSection:
    loss: DistillLoss = DistillLoss.kl
    tau: float = 0.01  # KL temperature of the teacher's softmax
    states_per_teacher: int = 20000  # teacher states collected per skill (epsilon below)
    collect_epsilon: float = 0.05  # the teachers act epsilon-greedily while their states are collected
    # gradient steps over all teachers (in turn); 3000 left a shards head at 0.80 of its teacher; with three
    # teachers 10000 left one at 0.89 on 1 seed of 3, 20000 every head >= 0.93 on 3 of 3 (distill_steps_dqfd_hp.md)
    steps: int = 20000
    batch_size: int = 128  # minibatches drawn per teacher in turn
    switch_every: int = 1  # gradient steps on one teacher before the next one's turn (the report's teacher switch period)
    save_every: int = 1000  # gradient steps between checkpoints of the student in training (a killed run resumes)
    primitive_head: bool = False  # the report's primitive-action head beside the skill heads, trained on every teacher
    freeze_trunk: bool = False  # growing a student: train only the new heads (old heads stay exact)
    rehearse: bool = False  # growing with a free trunk: keep distilling the old teachers beside the new ones
    test_episodes: int = 20  # greedy test episodes per head and per teacher
    batched_tests: bool = True  # embedded minigames: one test episode per world of the batched core (2-12x faster)
    agreement_states: int = 2000  # held-out teacher states for the greedy-action agreement


@dataclass
class StudentConfig:
    """:class:`~sc2hrl.networks.multihead.MultiHeadNet`'s trunk (the heads come from the teachers)."""

    kind: str = "fully_conv"  # fully_conv (a 1x1 conv head per skill) | mlp (a linear head per skill)
    channels: list[int] = field(default_factory=lambda: [16, 30])  # fully_conv trunk (3 heads: 0.32 of 3 teachers)
    kernels: list[int] = field(default_factory=lambda: [5, 3])
    hidden: list[int] = field(default_factory=lambda: [256])  # mlp trunk
    input_scale: float = 1.0


@dataclass
class DistillConfig:
    skills: list[str] = MISSING  # teacher run directories (same env.observation shape: the trunk is shared)
    student: str | None = None  # grow this distill.py run by one head per new skill
    checkpoint: str = "best"  # teachers' checkpoint: best (latest where missing) | latest | a file name
    network: StudentConfig = field(default_factory=StudentConfig)
    optim: Any = MISSING  # the optim group (conf/distill.yaml: adam at lr 1e-3)
    distill: DistillSection = field(default_factory=DistillSection)
    seed: int = 0
    device: str = "auto"
    num_threads: int = 1
    engine_kernel: EngineKernel = EngineKernel.auto  # the embedded engine's game loop: auto | numba | numpy (same results)
    progress: bool | None = None  # null: a progress bar only when stderr is a terminal


def register_distill_configs(cs) -> None:
    cs.store(name="distill_schema", node=DistillConfig)
