"""A trained run as a pysc2 agent: ``pysc2.agents.base_agent.BaseAgent`` over a run directory.

It plays through pysc2's own ``run_loop`` on any pysc2 env (the embedded engine or the real
game), using the run's own observation reduction and action space, greedily. Any agent option
works (a DQN run, an HDRLN run: its options read the step infos built here)::

    from pysc2.env import run_loop
    from sc2hrl.engine import make_env
    from sc2hrl.loops.pysc2_agent import TrainedAgent

    agent = TrainedAgent("outputs/2026-12-13/17-25-00", checkpoint="best")
    run_loop.run_loop([agent], make_env("MoveToBeacon"), max_episodes=5)

Where the run's actions need a selection first (Move_screen unavailable), the agent spends that
pysc2 step on ``select_army``; the trained MinigameEnv did the same inside one of its steps.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from omegaconf import OmegaConf
from pysc2.agents import base_agent
from pysc2.lib import actions

from sc2hrl.config.errors import ConfigError
from sc2hrl.config.run_config import load_run_config
from sc2hrl.config.validate import resolve_device
from sc2hrl.engine.functions import NO_OP, SELECT_ARMY
from sc2hrl.envs import channels as ch
from sc2hrl.wiring.agents import load_acting_agent
from sc2hrl.wiring.envs import build_env


class TrainedAgent(base_agent.BaseAgent):
    """Greedy play of a minigame run's checkpoint (``latest``, ``best`` or a file name), acting
    through the :class:`~sc2hrl.agents.base.Actor` interface only (no replay is built)."""

    def __init__(self, run: str | Path, checkpoint: str = "latest", device: str = "cpu"):
        super().__init__()
        run_dir, cfg = load_run_config(run)
        if "map_name" not in cfg.env:
            raise ConfigError(f"run: {run_dir} is not a minigame run (env has no map_name)")
        if OmegaConf.select(cfg, "action_space.per_unit", default=False):
            raise ConfigError(f"run: {run_dir} has action_space.per_unit=true: each of its steps is a "
                              "select_point and a command, two pysc2 actions; play it with evaluate.py")
        env = build_env(cfg)  # built lazily: only its parts are used here, no game starts
        self.minigame = env.unwrapped
        # env.channels: the planes the run's observation ends with, drawn here from each pysc2 timestep
        self.channels = ch.build(cfg.env.get("channels"), self.minigame, 1)
        self.actor, _ = load_acting_agent(run_dir, cfg, env, checkpoint, resolve_device(device),
                                          best_falls_back=False)
        self.map_name = str(cfg.env.map_name)

    def reset(self):
        super().reset()
        self.actor.reset_streams([0])
        for channel in self.channels:
            channel.reset(0)

    def step(self, obs):
        super().step(obs)
        available = obs.observation["available_actions"]
        parts = self.minigame.actions
        if parts.function_of(0) not in available:  # every action of these spaces needs the army selected
            return actions.FunctionCall(SELECT_ARMY if SELECT_ARMY in available else NO_OP,
                                        [[0]] if SELECT_ARMY in available else [])
        observation, info = self.minigame.observe(obs)
        if self.channels:
            planes = [c.draw(0, info) for c in self.channels]
            observation = np.concatenate([observation, *(p.astype(observation.dtype) for p in planes)])
        index = int(self.actor.act_batch(observation[None], [info], streams=[0])[0])
        screen = self.minigame.screen() if parts.needs_screen else None
        function_id = parts.function_of(index)
        target = parts.target(index, info["army_xy"], info.get("enemy_xy"), screen)
        for channel in self.channels:  # the action taken (the order channel's mark of the last command)
            channel.before_step(0, index)
        if target is None or function_id not in available:
            return actions.FunctionCall(NO_OP, [])
        return actions.FunctionCall(function_id, [[0], list(target)])


class EpisodeScores(base_agent.BaseAgent):
    """Any pysc2 agent (``inner``), recording each episode's score (the sum of its rewards) in
    ``scores`` as it plays through pysc2's ``run_loop``."""

    def __init__(self, inner: base_agent.BaseAgent):
        super().__init__()
        self.inner, self.scores = inner, []

    def setup(self, obs_spec, action_spec):
        super().setup(obs_spec, action_spec)
        self.inner.setup(obs_spec, action_spec)

    def reset(self):
        super().reset()
        self.inner.reset()
        self.scores.append(0.0)

    def step(self, obs):
        self.scores[-1] += obs.reward
        return self.inner.step(obs)
