"""Build a run's envs from its config (shared by train, evaluate, distill and the pysc2 adapter)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
from hydra.errors import InstantiationException
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

import sc2hrl.envs  # noqa: F401 - registers sc2hrl's gymnasium ids
from sc2hrl.config.errors import ConfigError
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.minigame_schema import MinigameEnvConfig
from sc2hrl.envs.vector import SyncVectorEnv
from sc2hrl.envs.view import see

# the training loop's business (expert, num_envs, batched) and this module's (channels), not the env constructor's
LOOP_KEYS = ("expert", "num_envs", "batched", "channels", "vector")
# MinigameEnvConfig keys the batched core uses; the others must keep their defaults with env.batched=true
BATCHED_KEYS = ("map_name", "screen_size", "step_mul", "game_steps_per_episode", "observation", "target",
                "info_screen")


def make_env(id: str, kwargs: Mapping[str, Any] | None = None, max_episode_steps: int | None = None,
             render_mode: str | None = None) -> gym.Env:  # noqa: A002 - gymnasium's own name
    """``gymnasium.make`` with a clear one-line error for an unknown id.

    Args:
        id: a registered gymnasium id, e.g. ``sc2hrl/ToyCartPole-v0`` or ``CartPole-v1``.
        kwargs: constructor arguments of the env.
        max_episode_steps: overrides the registered time limit when given.
        render_mode: gymnasium render mode (``rgb_array`` for GIFs).
    """
    if id not in gym.registry:
        close = sorted(k for k in gym.registry if k.split("/")[-1].lower()[:4] == id.split("/")[-1].lower()[:4])
        hint = f" (did you mean {', '.join(close[:5])}?)" if close else ""
        raise ValueError(f"env.id: unknown gymnasium id {id!r}{hint}")
    extra = {"max_episode_steps": max_episode_steps} if max_episode_steps else {}
    if render_mode:
        extra["render_mode"] = render_mode
    return gym.make(id, **dict(kwargs or {}), **extra)


def build_env(cfg: DictConfig, render_mode: str | None = None) -> gym.Env:
    """The env of ``cfg.env`` with the ``action_space`` option installed, seen through ``env.channels``
    (and the action space's mask, ``sc2hrl.envs.view``), with the ``reward`` option.

    An env option with a ``_target_`` (the minigames) is instantiated (all keys but
    :data:`LOOP_KEYS` go to the constructor); one without (the ``EnvConfig`` schema: toy
    problems, plain gymnasium ids) goes through :func:`make_env`.
    """
    env_cfg = cfg.env
    if "_target_" in env_cfg:
        node = OmegaConf.masked_copy(env_cfg, [k for k in env_cfg if k not in LOOP_KEYS])
        try:
            env = instantiate(node, **({"render_mode": render_mode} if render_mode else {}))
        except InstantiationException as e:  # surface "the game is not installed" as our one line
            if isinstance(e.__cause__, FileNotFoundError):
                raise e.__cause__ from None
            raise
    else:
        env = make_env(env_cfg.id, OmegaConf.to_container(env_cfg.kwargs), env_cfg.max_episode_steps, render_mode)
    return _compose(cfg, env)


def _compose(cfg: DictConfig, env):
    """What the actions do, what the agent sees and may do, what it is rewarded for, in that order:
    a channel reads the installed action space, a mask the channels' planes."""
    env = instantiate(cfg.action_space)(env)
    env = see(env, _channels(cfg))
    return instantiate(cfg.reward)(env)


def _channels(cfg: DictConfig) -> list:
    entries = cfg.env.get("channels")
    return [] if entries is None else OmegaConf.to_container(entries, resolve=True)


def build_vector_env(cfg: DictConfig) -> gym.vector.VectorEnv:
    """``env.num_envs`` copies of :func:`build_env` stepped together (``sc2hrl.envs.vector``'s
    SyncVectorEnv), autoreset disabled (the training loop resets each finished env itself, so
    checkpoints see the state before a reset)."""
    n = int(cfg.env.get("num_envs", 1))
    kind = str(cfg.env.get("vector", "sync"))
    if cfg.env.get("batched", False):
        if kind != "sync":
            raise ConfigError("env.vector=async runs façades in subprocesses; env.batched=true is one batched core")
        return build_batched_env(cfg, n)
    if kind == "async":  # one subprocess per env (forked: the config and the package are there already)
        return gym.vector.AsyncVectorEnv([lambda: build_env(cfg) for _ in range(n)], context="fork",
                                         autoreset_mode=gym.vector.AutoresetMode.DISABLED)
    if kind != "sync":
        raise ConfigError(f"env.vector: unknown {kind!r}, choose sync or async")
    return SyncVectorEnv([lambda: build_env(cfg) for _ in range(n)], autoreset_mode=gym.vector.AutoresetMode.DISABLED)


def build_batched_env(cfg: DictConfig, n: int) -> gym.vector.VectorEnv:
    """``env.batched=true``: all worlds in one batched engine core (embedded minigames only).

    Every env key the core does not use must keep its default: a changed one is an error naming
    it (it would be silently dropped otherwise)."""
    if "map_name" not in cfg.env:
        raise ConfigError("env.batched=true needs a minigame env (env=move2beacon, ...)")
    defaults = OmegaConf.structured(MinigameEnvConfig)
    for key in cfg.env:
        # use_feature_units: the batched core reads its own units (action_space.per_unit); the
        # façades that evaluate the same run need it
        if key in BATCHED_KEYS or key in LOOP_KEYS or key in ("_target_", "use_feature_units"):
            continue
        if OmegaConf.select(cfg.env, key) != OmegaConf.select(defaults, key):
            raise ConfigError(f"env.{key} does not apply with env.batched=true (the batched engine core "
                              f"ignores it): keep its default {OmegaConf.select(defaults, key)!r} or set "
                              "env.batched=false")
    kwargs = {k: instantiate(cfg.env[k]) if k == "observation" else cfg.env[k] for k in BATCHED_KEYS}
    # supervised episodes: the scripted expert reads army and target from each step's info
    scene = int(OmegaConf.select(cfg, "agent.supervised_episodes", default=0) or 0) > 0
    return _compose(cfg, BatchedMinigameEnv(num_envs=n, seed=cfg.seed, info_scene=scene, **kwargs))


def first_env(env: gym.Env) -> gym.Env:
    """The env itself, the first sub-env of a vector env of envs, or the batched core itself."""
    return env.envs[0] if hasattr(env, "envs") else env


def action_mask_of(env: gym.Env):
    """The allowed actions as a function of the observation (``obs batch -> bool (batch, n_actions)``)
    that a wrapper of ``env`` (or of its first sub-env) offers as ``action_mask``, or None."""
    e = first_env(env)
    while isinstance(e, (gym.Wrapper, gym.vector.VectorWrapper)):
        mask = e.__dict__.get("action_mask")
        if mask is not None:
            return mask
        e = e.env
    return None


def interface_of(env: gym.Env):
    """The pysc2-call interface of an ``action_space=pysc2`` env (``sc2hrl.envs.sc2le``), or None."""
    e = first_env(env)
    return getattr(getattr(e, "unwrapped", e), "interface", None)


def spaces_of(env: gym.Env) -> tuple[tuple[int, ...], int]:
    """Observation shape and number of discrete actions (``action_space=pysc2``: of functions), with a
    clear error for other spaces."""
    action_space = getattr(env, "single_action_space", env.action_space)
    observation_space = getattr(env, "single_observation_space", env.observation_space)
    interface = interface_of(env)
    if interface is not None:
        return tuple(observation_space.shape), int(interface.n_functions)
    if not isinstance(action_space, gym.spaces.Discrete):
        raise ConfigError(f"the agents need a discrete action space, env has {action_space}; "
                          "use a toy env (sc2hrl/Toy*) or an action_space option that discretises it")
    return tuple(observation_space.shape), int(action_space.n)


def build_expert(cfg: DictConfig, env: gym.Env) -> Any:
    """The env's scripted expert, or None."""
    if cfg.env.get("expert") is None:
        return None
    single = first_env(env) or env
    values = getattr(single.unwrapped, "action_values", None)
    return instantiate(cfg.env.expert, **({"action_values": list(values)} if values is not None else {}))
