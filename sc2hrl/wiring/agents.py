"""Build a run's agent from its config: ``instantiate`` of the ``agent`` node's ``_target_`` tree.

The agent option names a callable ``(spec, **hyperparameters) -> Agent`` (``from_spec``, see
``sc2hrl.agents.base``); its nested ``_target_`` nodes (policy module, skills) arrive as partials.
This module adds what only the run knows: the :class:`~sc2hrl.agents.base.AgentSpec` (sizes,
device, seed, the ``network`` and ``optim`` groups as factories, the env) and the shared
``replay`` and ``schedule`` groups, handed in as ``replay`` and ``epsilon`` where the target
takes them. A group set for an agent that takes no such argument is an error naming it.
"""

from __future__ import annotations

import inspect
from pathlib import Path

import gymnasium as gym
import torch
from hydra.errors import InstantiationException
from hydra.utils import get_method, instantiate
from omegaconf import DictConfig

from sc2hrl.agents.base import Agent, AgentSpec
from sc2hrl.config.errors import ConfigError
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.wiring.envs import action_mask_of, build_expert, first_env, interface_of, spaces_of

SHARED_GROUPS = {"replay": "replay", "schedule": "epsilon"}  # config group -> from_spec argument


def agent_spec(cfg: DictConfig, env: gym.Env, device: torch.device) -> AgentSpec:
    """The call-time half of an agent's construction, from the run's env and config."""
    obs_shape, n_actions = spaces_of(env)
    interface = interface_of(env)
    extra = {} if interface is None else {"interface": interface}

    def network(in_shape, n: int) -> torch.nn.Module:
        return instantiate(cfg.network, in_shape=list(in_shape), n_actions=int(n), **extra).to(device)

    return AgentSpec(obs_shape=obs_shape, n_actions=n_actions, num_envs=int(getattr(env, "num_envs", 1)),
                     device=device, seed=int(cfg.seed), network=network, optimizer=instantiate(cfg.optim),
                     expert=build_expert(cfg, env), env=first_env(env), action_mask=action_mask_of(env),
                     interface=interface)


def build_agent(cfg: DictConfig, env: gym.Env, device: torch.device, acting_only: bool = False) -> Agent:
    """The agent of ``cfg.agent`` for ``env``. ``acting_only``: no replay is allocated (evaluation,
    the pysc2 adapter); such an agent acts and restores checkpoints but cannot learn."""
    target = cfg.agent.get("_target_")
    if target is None:
        raise ConfigError("agent: the agent option has no _target_ (see conf/agent/dqn.yaml)")
    params = inspect.signature(get_method(target)).parameters
    shared = {}
    for group, argument in SHARED_GROUPS.items():
        node = cfg.get(group)
        if node is None:
            continue
        if argument not in params:
            raise ConfigError(f"{group}: the {group} group does not apply to agent {target} "
                              f"(set {group}=null or ~{group})")
        shared[argument] = None if acting_only and group == "replay" else instantiate(node)
    try:
        return instantiate(cfg.agent, _partial_=True)(spec=agent_spec(cfg, env, device), **shared)
    except InstantiationException as e:  # a network or optimiser refusing its arguments
        cause = e.__cause__ or e
        raise ConfigError(str(cause).splitlines()[0] if isinstance(cause, ValueError) else
                          f"{type(cause).__name__}: {str(cause).splitlines()[0]}") from e
    except TypeError as e:  # an agent key its from_spec does not take (e.g. +agent.foo=1)
        raise ConfigError(f"agent: {e}") from e
    except ValueError as e:  # the constructors' one-line messages name the key
        raise ConfigError(str(e)) from e


def load_acting_agent(run_dir: Path, cfg: DictConfig, env: gym.Env, checkpoint: str = "best",
                      device: torch.device | str = "cpu", best_falls_back: bool = True) -> tuple[Agent, Path]:
    """The trained agent of a run directory, ready to act: built from the run's config ``cfg`` for
    ``env`` with no replay (:func:`build_agent`'s ``acting_only``), the weights of ``checkpoint``
    (``best``, ``latest``, a file name: :func:`sc2hrl.runs.checkpoints.resolve`) restored, in test
    mode. Returns the agent and the checkpoint's path."""
    device = torch.device(device)
    agent = build_agent(cfg, env, device, acting_only=True)
    path = ckpt.resolve(Path(run_dir), checkpoint, best_falls_back=best_falls_back)
    ckpt.restore_into(agent, ckpt.load(path, map_location=device)["agent"], path)
    agent.eval()
    return agent, path
