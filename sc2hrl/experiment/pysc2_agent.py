"""A trained run as a pysc2 agent: ``pysc2.agents.base_agent.BaseAgent`` over a run directory.

It plays through pysc2's own ``run_loop`` on any pysc2 env (the embedded engine or the real
game), using the run's own observation reduction and action space, greedily::

    from pysc2.env import run_loop
    from sc2hrl.engine import make_env
    from sc2hrl.experiment.pysc2_agent import TrainedAgent

    agent = TrainedAgent("outputs/2026-12-13/17-25-00", checkpoint="best")
    run_loop.run_loop([agent], make_env("MoveToBeacon"), max_episodes=5)

Where the run's action needs a selection first (Move_screen unavailable), the agent spends that
pysc2 step on ``select_army``; the trained MinigameEnv did the same inside one of its steps.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pysc2.agents import base_agent  # noqa: E402
from pysc2.lib import actions  # noqa: E402

from sc2hrl import pysc2_compat  # noqa: F401 - before pysc2
from sc2hrl.envs import observations as ob  # noqa: E402
from sc2hrl.experiment import checkpoint as ckpt  # noqa: E402
from sc2hrl.experiment.builders import build_agent, build_env  # noqa: E402
from sc2hrl.experiment.run_dir import load_run_config  # noqa: E402
from sc2hrl.experiment.validate import resolve_device  # noqa: E402

NO_OP, SELECT_ARMY = 0, 7


class TrainedAgent(base_agent.BaseAgent):
    """Greedy play of a minigame run's checkpoint (``latest``, ``best`` or a file name)."""

    def __init__(self, run: str | Path, checkpoint: str = "latest", device: str = "cpu"):
        super().__init__()
        run_dir, cfg = load_run_config(run)
        if "map_name" not in cfg.env:
            raise ValueError(f"run: {run_dir} is not a minigame run (env has no map_name)")
        env = build_env(cfg)  # built lazily: only its parts are used here, no game starts
        self.minigame = env.unwrapped
        self.agent = build_agent(cfg, env, resolve_device(device))
        name = {"latest": ckpt.LATEST, "best": ckpt.BEST}.get(checkpoint, checkpoint)
        self.agent.set_state(ckpt.load(run_dir / "checkpoints" / name)["agent"])
        self.agent.eval()
        self.map_name = str(cfg.env.map_name)

    def step(self, obs):
        super().step(obs)
        observation = obs.observation
        available = observation["available_actions"]
        parts = self.minigame.actions
        if parts.function_id not in available:
            return actions.FunctionCall(SELECT_ARMY if SELECT_ARMY in available else NO_OP,
                                        [[0]] if SELECT_ARMY in available else [])
        army = ob.army_position(np.asarray(observation["feature_screen"]))
        index = int(self.agent.greedy(self.minigame.observation(observation)[None])[0])
        target = parts.target(index, None if army is None else tuple(map(float, army)))
        if target is None:
            return actions.FunctionCall(NO_OP, [])
        return actions.FunctionCall(parts.function_id, [[0], list(target)])
