"""Build the leaf objects of a run from its config (shared by train, evaluate and distill)."""

from __future__ import annotations

import random
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from hydra.errors import InstantiationException
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from sc2hrl.agents.dqn import DQNAgent
from sc2hrl.envs.factory import make_env
from sc2hrl.learning import SCHEDULES, DQNPolicy, FrameReplayBuffer, ReplayBuffer


def _value(option: Any) -> str:
    """The string of an enum-typed config field (plain strings pass through)."""
    return str(getattr(option, "value", option))


def set_threads(num_threads: int) -> None:
    """``torch.set_num_threads`` (0 keeps torch's default)."""
    if num_threads < 0:
        raise ValueError(f"num_threads must be >= 0, got {num_threads}")
    if num_threads > 0:
        torch.set_num_threads(num_threads)


def seed_everything(seed: int) -> None:
    """Seed python's, numpy's and torch's global generators."""
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)


def build_env(cfg: DictConfig, render_mode: str | None = None) -> gym.Env:
    """The env of ``cfg.env`` wrapped by the ``action_space`` and ``reward`` options.

    An env option with a ``_target_`` (the minigames) is instantiated (all keys but ``expert``
    and ``num_envs`` go to the constructor); one without (the
    ``EnvConfig`` schema: toy problems, plain gymnasium ids) goes through :func:`make_env`.
    """
    env_cfg = cfg.env
    if "_target_" in env_cfg:  # `expert` and `num_envs` are the loop's business, not the constructor's
        node = OmegaConf.masked_copy(env_cfg, [k for k in env_cfg if k not in ("expert", "num_envs", "batched")])
        try:
            env = instantiate(node, **({"render_mode": render_mode} if render_mode else {}))
        except InstantiationException as e:  # surface "the game is not installed" as our one line
            if isinstance(e.__cause__, FileNotFoundError):
                raise e.__cause__ from None
            raise
    else:
        env = make_env(env_cfg.id, OmegaConf.to_container(env_cfg.kwargs), env_cfg.max_episode_steps, render_mode)
    env = instantiate(cfg.action_space)(env)
    env = instantiate(cfg.reward)(env)
    return env


def build_vector_env(cfg: DictConfig) -> gym.vector.VectorEnv:
    """``env.num_envs`` copies of :func:`build_env` stepped together, autoreset disabled (the
    training loop resets each finished env itself, so checkpoints see the state before a reset)."""
    n = int(cfg.env.get("num_envs", 1))
    if cfg.env.get("batched", False):
        return build_batched_env(cfg, n)
    return gym.vector.SyncVectorEnv([lambda: build_env(cfg) for _ in range(n)],
                                    autoreset_mode=gym.vector.AutoresetMode.DISABLED)


BATCHED_KEYS = ("map_name", "screen_size", "step_mul", "game_steps_per_episode", "observation", "target")


def build_batched_env(cfg: DictConfig, n: int) -> gym.vector.VectorEnv:
    """``env.batched=true``: all worlds in one batched engine core (embedded minigames only)."""
    from sc2hrl.envs.batched import BatchedMinigameEnv

    if _value(cfg.env.get("backend", "embedded")) != "embedded":
        raise ValueError("env.batched=true needs env.backend=embedded (the batched core is the engine's)")
    kwargs = {k: instantiate(cfg.env[k]) if k == "observation" else cfg.env[k] for k in BATCHED_KEYS}
    envs = BatchedMinigameEnv(num_envs=n, seed=cfg.seed, **kwargs)
    envs = instantiate(cfg.action_space)(envs)
    return instantiate(cfg.reward)(envs)


def spaces_of(env: gym.Env) -> tuple[tuple[int, ...], int]:
    """Observation shape and number of discrete actions, with a clear error for other spaces."""
    action_space = getattr(env, "single_action_space", env.action_space)
    observation_space = getattr(env, "single_observation_space", env.observation_space)
    if not isinstance(action_space, gym.spaces.Discrete):
        raise ValueError(f"DQN needs a discrete action space, env has {action_space}; "
                         "use a toy env (sc2hrl/Toy*) or an action_space option that discretises it")
    return tuple(observation_space.shape), int(action_space.n)


def build_expert(cfg: DictConfig, env: gym.Env) -> Any:
    """The env's scripted expert, or None."""
    if cfg.env.get("expert") is None:
        return None
    single = env.envs[0] if hasattr(env, "envs") else env
    values = getattr(single.unwrapped, "action_values", None)
    return instantiate(cfg.env.expert, **({"action_values": list(values)} if values is not None else {}))


def build_agent(cfg: DictConfig, env: gym.Env, device: torch.device):
    """The DQN agent of ``cfg.agent`` for ``env``; an agent config with ``skills`` (``agent=hdrln``)
    is the hierarchical agent, whose controller is such a DQN agent over its options."""
    if "skills" in cfg.agent:
        from sc2hrl.experiment.hierarchy import build_hdrln_agent

        return build_hdrln_agent(cfg, env, device)
    obs_shape, n_actions = spaces_of(env)
    return build_dqn_agent(cfg, obs_shape, n_actions, device, expert=build_expert(cfg, env),
                           num_envs=int(getattr(env, "num_envs", 1)))


def build_dqn_agent(cfg: DictConfig, obs_shape, n_actions: int, device: torch.device, expert=None,
                    num_envs: int = 1) -> DQNAgent:
    """Network -> replay -> policy module -> agent, each handed to the next (constructor injection)."""
    a = cfg.agent
    network = instantiate(cfg.network, in_shape=list(obs_shape), n_actions=n_actions).to(device)
    if a.get("replay_frames", False):  # one frame per transition; n-step s shares the s' n back
        replay = FrameReplayBuffer(a.replay_capacity, obs_shape, a.replay_dtype, device=device, seed=cfg.seed,
                                   streams=num_envs, lookback=a.n_step)
    else:
        replay = ReplayBuffer(a.replay_capacity, obs_shape, a.replay_dtype, device=device, seed=cfg.seed)
    policy = DQNPolicy(network, instantiate(cfg.optim), replay, gamma=a.gamma, loss=_value(a.loss),
                       double_dqn=a.double_dqn, grad_clip=a.grad_clip)
    epsilon = SCHEDULES[_value(a.get("eps_schedule", "exponential"))](a.eps_start, a.eps_end, a.eps_decay)
    return DQNAgent(policy, n_actions, epsilon, batch_size=a.batch_size, learning_starts=a.learning_starts,
                    train_frequency=a.train_frequency, gradient_steps=a.gradient_steps,
                    target_update_period=a.target_update_period,
                    target_update_unit=_value(a.target_update_unit),
                    device=device, seed=cfg.seed, expert=expert,
                    supervised_episodes=a.supervised_episodes, n_step=a.n_step, num_envs=num_envs)
