"""Structured-config schemas, registered in Hydra's ConfigStore: the ONE place of every default.

Each YAML option of a group lists its schema first in its defaults (``- base_dqn``) and sets only
what differs from it, so a misspelt key or a wrong type fails at composition with Hydra's own
message, before any work, and no default is written twice. Groups whose options are plain
``_target_`` nodes with no schema (network, action_space, reward) are checked against their
constructor's signature by Hydra at instantiation, and kept in struct mode like everything else.

Agent, replay, schedule and optimiser nodes mirror their constructors' arguments (``_target_``
nodes, ``sc2hrl.agents.base`` says how an agent is built from them).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from omegaconf import MISSING


class Loss(str, Enum):
    huber = "huber"
    mse = "mse"


class SkillKind(str, Enum):
    array = "array"  # a DSN array: one trained run directory per skill
    distilled = "distilled"  # the heads of a distilled multi-skill network (a distill.py run)
    scripted = "scripted"  # scripted skills (straight to the objective)
    none = "none"  # no skills: the controller alone (a flat DQN over the primitives)


class TargetUnit(str, Enum):
    episodes = "episodes"
    steps = "steps"


class EngineKernel(str, Enum):
    """The embedded engine's game loop (``sc2hrl.engine.mechanics.set_kernel``); both give the same state."""
    auto = "auto"  # numba where installed (it is a dependency), else numpy
    numba = "numba"  # the compiled loop, sc2hrl/engine/kernel.py
    numpy = "numpy"  # the vectorised numpy loop, sc2hrl/engine/mechanics.py


@dataclass
class EnvConfig:
    """A gymnasium env by id (toy problems, plain gymnasium envs)."""

    id: str = MISSING  # gymnasium id, e.g. sc2hrl/ToyCartPole-v0 or CartPole-v1
    kwargs: dict[str, Any] = field(default_factory=dict)  # env constructor arguments
    max_episode_steps: int | None = None  # overrides the registered time limit
    num_envs: int = 1  # envs stepped together (one batched forward pass per step)
    vector: str = "sync"  # sync: the envs in this process; async: one subprocess each (gymnasium's AsyncVectorEnv)
    expert: Any = None  # _target_ node of a scripted expert for supervised episodes


# -- the replay group (replay=uniform|frames) ------------------------------------------------
@dataclass
class UniformReplayConfig:
    """:class:`~sc2hrl.learning.replay.ReplayBuffer`: whole transitions, sampled uniformly."""

    _target_: str = "sc2hrl.learning.replay.ReplayBuffer"
    _partial_: bool = True  # completed with obs_shape, device, seed, streams, lookback at build time
    capacity: int = 100000  # transitions, preallocated
    obs_dtype: str = "float32"  # storage dtype of observations (uint8 for screens: 4x smaller)
    keep_expert: bool = False  # never overwrite the supervised episodes' demonstrations (DQfD)
    expert_fraction: float | None = None  # share of each batch drawn from them (None: their share)


@dataclass
class FrameReplayConfig(UniformReplayConfig):
    """:class:`~sc2hrl.learning.frame_replay.FrameReplayBuffer`: each frame stored once (s' shared
    with the stream's next s), ~half the memory of the uniform buffer, for screens."""

    _target_: str = "sc2hrl.learning.frame_replay.FrameReplayBuffer"
    obs_dtype: str = "uint8"


# -- the schedule group (schedule=exponential|linear) -----------------------------------------
@dataclass
class ExponentialScheduleConfig:
    """The report's epsilon: ``end + (start - end) * exp(-steps / decay)``."""

    _target_: str = "sc2hrl.learning.schedules.ExponentialEpsilon"
    start: float = 0.95
    end: float = 0.01
    decay: float = 40000.0  # e-folding time in env steps


@dataclass
class LinearScheduleConfig:
    """SB3's and CleanRL's epsilon: linear from ``start`` to ``end`` over ``decay`` env steps."""

    _target_: str = "sc2hrl.learning.schedules.LinearEpsilon"
    start: float = 1.0
    end: float = 0.05
    decay: float = 10000.0  # env steps


# -- the optim group ---------------------------------------------------------------------------
@dataclass
class AdamConfig:
    _target_: str = "torch.optim.Adam"
    _partial_: bool = True  # completed with the parameters by the policy module
    lr: float = 1.0e-4
    eps: float = 1.0e-8
    fused: bool = True  # one C++ kernel per step (CPU needs torch >= 2.4; DQNPolicy falls back to foreach)


@dataclass
class RMSpropConfig:
    _target_: str = "torch.optim.RMSprop"
    _partial_: bool = True
    lr: float = 1.0e-4
    alpha: float = 0.95
    eps: float = 0.01


# -- the agent group ---------------------------------------------------------------------------
@dataclass
class DQNPolicyConfig:
    """:class:`~sc2hrl.learning.dqn.DQNPolicy`, the report's policy module (its learning rule)."""

    _target_: str = "sc2hrl.learning.dqn.DQNPolicy"
    _partial_: bool = True  # completed with network, optimizer and replay by DQNAgent.from_spec
    gamma: float = 0.99  # discount
    loss: Loss = Loss.huber  # TD loss: huber or mse (the report's squared error)
    double_dqn: bool = True  # Double DQN target (the report: false)
    grad_clip: float = 10.0  # max grad norm, 0 disables
    margin: float = 0.0  # DQfD's large margin on expert transitions (supervised episodes); 0 disables
    margin_weight: float = 1.0  # weight of that loss beside the TD loss


@dataclass
class DQNAgentConfig:
    """:class:`~sc2hrl.agents.dqn.DQNAgent` (the report's hyperparameter names where it had them);
    its exploration is the ``schedule`` group, its memory the ``replay`` group."""

    _target_: str = "sc2hrl.agents.dqn.DQNAgent.from_spec"
    batch_size: int = 128  # mini-batch size of each gradient step
    learning_starts: int = 1000  # env steps before the first update
    train_frequency: int = 1  # env steps between updates
    gradient_steps: int = 1  # gradient steps per update
    target_update_period: int = 5  # copy the target every N units
    target_update_unit: TargetUnit = TargetUnit.episodes  # the report used episodes
    supervised_episodes: int = 0  # first N episodes acted by env.expert
    pretrain_steps: int = 0  # DQfD's pre-training: gradient steps on those episodes alone when they end
    n_step: int = 1  # n-step returns (1: plain one-step DQN)
    policy: DQNPolicyConfig = field(default_factory=DQNPolicyConfig)


@dataclass
class SkillsConfig:
    """:func:`sc2hrl.wiring.skills.build_skills`, completed with the env's screen geometry."""

    _target_: str = "sc2hrl.wiring.skills.build_skills"
    _partial_: bool = True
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
    # kind=distilled: the student's primitive-action head (distill.primitive_head=true) as one more option,
    # one step per choice (the 2019 report's student had that head beside its skill heads)
    primitive_head: bool = False


@dataclass
class PrimitivesConfig:
    directions: int = 4  # compass moves offered to the controller (0, 4 or 8); a toy problem: non-zero offers its actions
    length: float = 8.0  # pixels per move
    function: str = "Attack_screen"  # attack-move: the army fights what it meets on the way


@dataclass
class HDRLNAgentConfig(DQNAgentConfig):
    """:class:`~sc2hrl.agents.hdrln.HDRLNAgent`: a DQN controller over options (the DQN agent's
    hyperparameters) and its options."""

    _target_: str = "sc2hrl.agents.hdrln.HDRLNAgent.from_spec"
    skills: SkillsConfig = field(default_factory=SkillsConfig)
    primitives: PrimitivesConfig = field(default_factory=PrimitivesConfig)
    # the report's initiation sets: a skill whose objective is not on screen cannot be chosen (the
    # controller's greedy and random choices alike), and the TD target maximises over the options
    # that may start in s'
    initiation_sets: bool = False
    # exploration only: the controller's random choices are drawn among the options that may start
    # (a skill where its objective is on screen); greedy choices and targets stay free
    explore_initiation: bool = False
    # each env reward enters the controller's return clipped to [-1, 1] (a roach's +10 counts as a
    # beacon's +1); the reported score stays the game's
    clip_rewards: bool = False
    # subtracted from each option's return once per decision (Harb et al. 2018's deliberation
    # cost): a skill of k steps pays it once, k primitive moves k times; the score stays the game's
    deliberation_cost: float = 0.0


@dataclass
class PPOAgentConfig:
    """:class:`~sc2hrl.agents.ppo.PPOAgent` (CleanRL's PPO defaults); no replay, no epsilon: its
    network is the ``network=actor_critic`` group, its optimiser the ``optim`` group."""

    _target_: str = "sc2hrl.agents.ppo.PPOAgent.from_spec"
    rollout_steps: int = 128  # env steps per stream between updates (rollout = rollout_steps x env.num_envs)
    epochs: int = 4  # passes over each rollout
    minibatches: int = 4  # minibatches per pass
    gamma: float = 0.99  # discount
    gae_lambda: float = 0.95  # GAE's lambda
    clip: float = 0.2  # ratio clipping (and value clipping with clip_value)
    value_coef: float = 0.5  # weight of the value loss
    entropy_coef: float = 0.01  # weight of the entropy bonus
    max_grad_norm: float = 0.5  # global gradient norm clip, 0 disables
    clip_value: bool = True  # PPO2's clipped value loss
    normalize_advantages: bool = True  # per minibatch
    anneal_steps: int | None = None  # anneal the learning rate linearly to 0 over this many env steps
    sample_in_eval: bool = False  # testing mode samples instead of taking the most likely action
    # float32, or bfloat16: the network's forward passes under torch.autocast (weights, optimiser and
    # losses stay float32); the generic agent trains 1.3-1.7x faster on 64 worlds of an AVX512-BF16 CPU
    precision: str = "float32"


@dataclass
class TrainSection:
    episodes: int = 3000  # the report's EPISODES
    max_steps: int | None = None  # stop at this many env steps if reached first
    model_save_period: int = 50  # checkpoint every N episodes (plus at the end and on Ctrl-C/SIGTERM)
    keep_checkpoints: int = 0  # keep the last N periodic checkpoints; 0 keeps all (evaluate checkpoint=all)
    save_replay: bool = False  # include the replay in checkpoints (exact resume, bigger files)
    progress: bool | None = None  # progress bar; null: only when stderr is a terminal
    log_every_episodes: int = 1  # TensorBoard/CSV rows every N episodes


@dataclass
class EvalSection:
    every_episodes: int = 0  # periodic greedy evaluation during training; 0 disables
    every_steps: int = 0  # also (or instead) at the first episode end past every N env steps; 0 disables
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
    replay: Any = None  # the agent's memory (replay=uniform|frames; null for agents without one)
    schedule: Any = None  # the agent's exploration (schedule=exponential|linear; null for none)
    train: TrainSection = field(default_factory=TrainSection)
    eval: EvalSection = field(default_factory=EvalSection)
    seed: int = 0  # seeds python, numpy, torch, the envs and the replay sampler
    device: str = "auto"  # auto (cuda when present), cpu, cuda, cuda:1, ...
    num_threads: int = 1  # torch (and numpy BLAS) CPU threads; 1 is fastest for small nets beside a Python env loop; 0 = torch default
    engine_kernel: EngineKernel = EngineKernel.auto  # the embedded engine's game loop: auto | numba | numpy (same results)
    resume: str | None = None  # a run directory to continue


@dataclass
class EvaluateConfig:
    run: str = MISSING  # the run directory to evaluate (its .hydra/config.yaml rebuilds the setup)
    episodes: int = 100  # test episodes per checkpoint
    checkpoint: str = "latest"  # latest | best | all | a file name in checkpoints/
    num_envs: int = 16  # envs stepped together (one batched forward pass per step)
    seed: int = 12345  # test episode i is reset with seed + i
    batched: bool = False  # embedded minigames: one test episode per world of one batched core seeded `seed`
    device: str = "auto"
    num_threads: int = 1  # torch (and numpy BLAS) CPU threads; 0 = the libraries' defaults
    engine_kernel: EngineKernel = EngineKernel.auto  # the embedded engine's game loop: auto | numba | numpy (same results)
    reset_options: dict[str, Any] = field(default_factory=dict)
    progress: bool | None = None  # null: a progress bar only when stderr is a terminal
    gif: int = 0  # also save the first N test episodes of the last checkpoint as animated GIFs
    epsilon: float = 0.0  # a uniform action with this probability per step (an HDRLN run: a uniform option per decision; 0: greedy; DQN's Atari tests: 0.05)
    # minigame grid/screen runs: test with action_space.mask_own_cell set to this (null: as trained; true:
    # the actions onto the own units' cells, per-unit runs the unit in turn's, are not taken, a run
    # trained without the mask included)
    mask_own_cell: bool | None = None
    # the same for action_space.mask_off_objective (true: only the clicks onto the objective's cells)
    mask_off_objective: bool | None = None
