"""Structured-config schemas, registered in Hydra's ConfigStore.

Each YAML option of a group lists its schema first in its defaults (``- base_dqn``), so that a
misspelt key or a wrong type fails at composition with Hydra's own message, before any work.
Groups whose options are plain ``_target_`` nodes (network, optim, action_space, reward) are
checked against their constructor's signature by Hydra at instantiation, and kept in struct
mode like everything else.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING


class Loss(str, Enum):
    huber = "huber"
    mse = "mse"


class EpsSchedule(str, Enum):
    exponential = "exponential"
    linear = "linear"


class TargetUnit(str, Enum):
    episodes = "episodes"
    steps = "steps"


@dataclass
class EnvConfig:
    """A gymnasium env by id (toy problems, plain gymnasium envs)."""

    id: str = MISSING  # gymnasium id, e.g. sc2hrl/ToyCartPole-v0 or CartPole-v1
    kwargs: dict[str, Any] = field(default_factory=dict)  # env constructor arguments
    max_episode_steps: int | None = None  # overrides the registered time limit
    num_envs: int = 1  # envs stepped together (1 in the foundation loop)
    expert: Any = None  # _target_ node of a scripted expert for supervised episodes


@dataclass
class DQNAgentConfig:
    """The DQN agent and its policy module (the report's hyperparameter names)."""

    gamma: float = 0.99  # discount
    batch_size: int = 128  # mini-batch size of each gradient step
    eps_start: float = 0.95  # eps = end + (start - end) * exp(-steps / decay)
    eps_end: float = 0.01
    eps_decay: float = 40000.0  # in env steps: the e-folding time (exponential) or the duration (linear)
    eps_schedule: EpsSchedule = EpsSchedule.exponential  # the report's exp decay, or linear (SB3, CleanRL)
    target_update_period: int = 5  # copy the target every N units
    target_update_unit: TargetUnit = TargetUnit.episodes  # the report used episodes
    replay_capacity: int = 100000  # transitions, preallocated
    replay_dtype: str = "float32"  # storage dtype of observations (uint8 for screens)
    replay_frames: bool = False  # store each frame once (s' shares the next s): ~half the memory, for screens
    learning_starts: int = 1000  # env steps before the first update
    train_frequency: int = 1  # env steps between updates
    gradient_steps: int = 1  # gradient steps per update
    loss: Loss = Loss.huber  # TD loss: huber or mse
    double_dqn: bool = True  # Double DQN target
    grad_clip: float = 10.0  # max grad norm, 0 disables
    supervised_episodes: int = 0  # first N episodes acted by env.expert
    n_step: int = 1  # n-step returns (1: plain one-step DQN)


@dataclass
class TrainSection:
    episodes: int = 3000  # the report's EPISODES
    max_steps: int | None = None  # stop at this many env steps if reached first
    model_save_period: int = 50  # checkpoint every N episodes (plus at the end and on interrupt)
    keep_checkpoints: int = 0  # keep the last N periodic checkpoints; 0 keeps all
    save_replay: bool = False  # include the replay in checkpoints (exact resume, bigger files)
    progress: bool | None = None  # progress bar; null: only when stderr is a terminal
    log_every_episodes: int = 1  # TensorBoard/CSV rows every N episodes


@dataclass
class EvalSection:
    every_episodes: int = 0  # periodic greedy evaluation during training; 0 disables
    episodes: int = 10  # test episodes per evaluation
    num_envs: int = 8  # envs stepped together during evaluation
    reset_options: dict[str, Any] = field(default_factory=dict)  # e.g. {start: down} for pendulum
    stop_above: float | None = None  # early stop once an evaluation's mean return reaches this


@dataclass
class TrainConfig:
    env: Any = MISSING
    agent: Any = MISSING
    network: Any = MISSING
    optim: Any = MISSING
    action_space: Any = MISSING
    reward: Any = MISSING
    train: TrainSection = field(default_factory=TrainSection)
    eval: EvalSection = field(default_factory=EvalSection)
    seed: int = 0  # seeds python, numpy, torch, the envs and the replay sampler
    device: str = "auto"  # auto (cuda when present), cpu, cuda, cuda:1, ...
    num_threads: int = 1  # torch CPU threads; 1 is fastest for small nets beside a Python env loop; 0 = torch default
    resume: str | None = None  # a run directory to continue


@dataclass
class EvaluateConfig:
    run: str = MISSING  # the run directory to evaluate
    episodes: int = 100  # test episodes per checkpoint
    checkpoint: str = "latest"  # latest | best | all | a file name in checkpoints/
    num_envs: int = 16  # envs stepped together
    seed: int = 12345  # seed of the test episodes
    device: str = "auto"
    num_threads: int = 1  # torch CPU threads; 0 = torch default
    reset_options: dict[str, Any] = field(default_factory=dict)
    progress: bool | None = None
    gif: int = 0  # also save the first N test episodes of the last checkpoint as animated GIFs


def register_configs() -> None:
    """Register every schema (idempotent; called by the entry points before composition)."""
    cs = ConfigStore.instance()
    cs.store(name="train_schema", node=TrainConfig)
    cs.store(name="evaluate_schema", node=EvaluateConfig)
    cs.store(group="env", name="base_env", node=EnvConfig)
    cs.store(group="agent", name="base_dqn", node=DQNAgentConfig)
    from sc2hrl.envs.minigame_schema import register_minigame_configs

    register_minigame_configs(cs)
    from sc2hrl.experiment.hierarchy_schema import register_hierarchy_configs

    register_hierarchy_configs(cs)
