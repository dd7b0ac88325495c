"""``EmbeddedSC2Env``: a drop-in for ``pysc2.env.sc2_env.SC2Env`` on the embedded engine.

Same constructor arguments that matter, same ``reset()/step()/observation_spec()/action_spec()``,
pysc2 ``TimeStep`` tuples (one per agent, here always one), observations with pysc2's named
arrays, actions as pysc2 ``FunctionCall`` validated the way pysc2 validates them. It drives one
world of :class:`sc2hrl.engine.core.BatchedWorld`.
"""

from __future__ import annotations

from pysc2.env import environment
from pysc2.lib import actions as sc_actions
from pysc2.lib import (
    features,
    point,
)

from sc2hrl.engine import actions as engine_actions
from sc2hrl.engine import observation
from sc2hrl.engine.core import BatchedWorld
from sc2hrl.engine.render import render_frame

MAP_SIZE = point.Point(64, 64)


def _first(x):
    return x[0] if isinstance(x, (list, tuple)) else x


class EmbeddedSC2Env(environment.Base):
    """A pysc2 environment running the embedded minigames (no game binary).

    Args:
      map_name: "MoveToBeacon", "CollectMineralShards", "DefeatRoaches" or "ComplexDomain"
        (a pysc2 ``maps.lib.Map`` instance is accepted too, by its name).
      players: accepted for compatibility; one agent plays.
      agent_interface_format: a pysc2 ``AgentInterfaceFormat`` (or a one-element list of them)
        with ``feature_dimensions``; ``use_feature_units`` is honoured.
      discount: discount of MID steps (pysc2's default 1.0).
      step_mul: game loops per agent step (default 8).
      game_steps_per_episode: episode limit in game loops; None or 0 = the map's own 1920.
      random_seed: seed of the episodes (same seed, same episodes, bit for bit).
      visualize: accepted, ignored (use :meth:`render_rgb`).
      **kwargs: other SC2Env arguments (realtime, ensure_available_actions, ...) are accepted
        and ignored.
    """

    def __init__(self, *, map_name=None, players=None, agent_interface_format=None, discount=1.0,
                 step_mul=None, game_steps_per_episode=None, random_seed=None, visualize=False,
                 **kwargs):
        del players, visualize, kwargs
        name = getattr(map_name, "name", map_name)
        aif = _first(agent_interface_format)
        if aif is None:
            raise ValueError("Please specify agent_interface_format")
        if aif.feature_dimensions is None:
            raise ValueError("The embedded engine needs feature_dimensions in the interface format")
        self._aif = aif
        self._features = features.Features(aif, map_size=MAP_SIZE, map_name=name)
        self._step_mul = int(step_mul or 8)
        self._discount = discount
        dims = aif.feature_dimensions
        self._screen = (int(dims.screen.x), int(dims.screen.y))
        self._minimap = (int(dims.minimap.x), int(dims.minimap.y))
        self._world = BatchedWorld(name, 1, seed=random_seed, screen_size=self._screen[0],
                                   step_mul=self._step_mul, episode_loops=game_steps_per_episode or None,
                                   auto_reset=False)
        self._map_name = name
        self._state = environment.StepType.LAST
        self._last_score = 0
        self._obs = None
        self._episode_count = 0

    @property
    def world(self):
        """The underlying one-world :class:`BatchedWorld`."""
        return self._world

    def observation_spec(self):
        """A tuple with the observation spec of the one agent (pysc2's format)."""
        return (self._features.observation_spec(),)

    def action_spec(self):
        """A tuple with pysc2's ``ValidActions`` of the one agent."""
        return (self._features.action_spec(),)

    def reset(self):
        """Start a new episode; returns ``(TimeStep(FIRST, 0, 0, obs),)``."""
        if self._episode_count:
            self._world.reset()
        self._episode_count += 1
        self._last_score = 0
        self._state = environment.StepType.FIRST
        return self._observe(())

    def step(self, actions, step_mul=None):
        """Apply one FunctionCall (or a list) per agent, advance ``step_mul`` game loops."""
        if self._state == environment.StepType.LAST:
            return self.reset()
        calls = actions[0] if len(actions) else sc_actions.FUNCTIONS.no_op()
        calls = list(calls) if isinstance(calls, list) else [calls]
        available = self._obs["available_actions"]
        checked = [engine_actions.validate(c, available, self._aif) for c in calls]
        for func, args in checked:
            engine_actions.apply(self._world, 0, func.id, args, self._screen, self._minimap)
        self._state = environment.StepType.MID
        self._world.advance(step_mul or self._step_mul)
        return self._observe([f.id for f, _ in checked if f.id != 0])

    def _observe(self, last_actions):
        w = self._world
        w.observe_fog()  # the fog of the moment of the observation (maps with fog of war)
        self._obs = observation.build(w, 0, self._aif, self._map_name, last_actions)
        score = int(w.score[0])
        reward = 0 if self._state == environment.StepType.FIRST else score - self._last_score
        self._last_score = score
        discount = self._discount
        if w.done[0]:
            self._state = environment.StepType.LAST
            if w.map_ended[0]:
                discount = 0.0  # the map ended the game (timer or defeat), as with the real game
        if self._state == environment.StepType.FIRST:
            discount = 0.0
        return (environment.TimeStep(step_type=self._state, reward=reward, discount=discount,
                                     observation=self._obs),)

    def render_rgb(self, size=256):
        """An RGB frame (size, size, 3) uint8 of the current world (see :mod:`.render`)."""
        return render_frame(self._world, 0, size)

    def close(self):
        """Nothing to free (no game process)."""

    def __del__(self):  # environment.Base calls close(); nothing else to do
        pass
