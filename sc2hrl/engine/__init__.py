"""Embedded StarCraft II minigames: a fast re-implementation usable in place of pysc2's SC2Env.

``make_env`` builds the pysc2 facade (:class:`EmbeddedSC2Env`); :class:`BatchedWorld` is the
native batched core for vectorised training. See docs/engine.md.
"""

from __future__ import annotations

from pysc2.lib import features

from sc2hrl.engine.core import BatchedWorld
from sc2hrl.engine.maps import MAPS, get_map
from sc2hrl.engine.sc2env import EmbeddedSC2Env

MAP_NAMES = tuple(MAPS)


def make_env(map_name, screen_size=64, minimap_size=64, step_mul=8, random_seed=None,
             use_feature_units=False, game_steps_per_episode=None):
    """An :class:`EmbeddedSC2Env` with square feature layers of the given sizes."""
    get_map(map_name)  # ValueError listing the known maps
    aif = features.AgentInterfaceFormat(
        feature_dimensions=features.Dimensions(screen=screen_size, minimap=minimap_size),
        use_feature_units=use_feature_units)
    return EmbeddedSC2Env(map_name=map_name, agent_interface_format=aif, step_mul=step_mul,
                          random_seed=random_seed, game_steps_per_episode=game_steps_per_episode)


__all__ = ["BatchedWorld", "EmbeddedSC2Env", "MAP_NAMES", "get_map", "make_env"]
