"""The ConfigStore registrar: every schema under its group and name, and the config resolvers.

The entry points call :func:`register_configs` before Hydra composes (``@hydra.main``); the
schemas themselves (``schemas``, ``distill_schema``, ``sc2hrl.envs.minigame_schema``) are plain
dataclasses that know nothing of the store.
"""

from __future__ import annotations

from hydra.core.config_store import ConfigStore

from sc2hrl.config.distill_schema import register_distill_configs
from sc2hrl.config.run_config import register_resolvers
from sc2hrl.config.schemas import (
    AdamConfig,
    DQNAgentConfig,
    EnvConfig,
    EvaluateConfig,
    ExponentialScheduleConfig,
    FrameReplayConfig,
    HDRLNAgentConfig,
    LinearScheduleConfig,
    PPOAgentConfig,
    RMSpropConfig,
    TrainConfig,
    UniformReplayConfig,
)
from sc2hrl.envs.minigame_schema import register_minigame_configs


def register_configs() -> None:
    """Register every schema and the config resolvers (idempotent; called by the entry points
    before composition)."""
    register_resolvers()
    cs = ConfigStore.instance()
    cs.store(name="train_schema", node=TrainConfig)
    cs.store(name="evaluate_schema", node=EvaluateConfig)
    cs.store(group="env", name="base_env", node=EnvConfig)
    cs.store(group="agent", name="base_dqn", node=DQNAgentConfig)
    cs.store(group="agent", name="base_hdrln", node=HDRLNAgentConfig)
    cs.store(group="agent", name="base_ppo", node=PPOAgentConfig)
    cs.store(group="replay", name="base_uniform", node=UniformReplayConfig)
    cs.store(group="replay", name="base_frames", node=FrameReplayConfig)
    cs.store(group="schedule", name="base_exponential", node=ExponentialScheduleConfig)
    cs.store(group="schedule", name="base_linear", node=LinearScheduleConfig)
    cs.store(group="optim", name="base_adam", node=AdamConfig)
    cs.store(group="optim", name="base_rmsprop", node=RMSpropConfig)
    register_minigame_configs(cs)
    register_distill_configs(cs)
