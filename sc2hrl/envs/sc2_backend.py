"""The two backends of the minigames (``env.backend``): the embedded engine or the real game.

Each builder returns a factory ``make(random_seed) -> pysc2 env`` with the same settings, so the
wrapper above never knows which one it got. The real game is checked *before* anything is
constructed: without it, :class:`SC2NotFoundError` says in one line what is missing and how to
fix it (instead of absl's ``UnparsedFlagAccessError`` and then a ``FileNotFoundError`` for
``~/StarCraftII/Versions``).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

from hydra.utils import get_class
from pysc2 import maps, run_configs
from pysc2.lib import sc_process

from sc2hrl import pysc2_compat
from sc2hrl.engine import get_map, make_env

Factory = Callable[[Any], Any]  # random_seed (int | None) -> pysc2-style env
FIX = ("install the StarCraft II Linux package (https://github.com/Blizzard/s2client-proto#downloads) "
       "and the mini_games maps (https://github.com/deepmind/pysc2#get-the-maps), set SC2PATH, "
       "or use env.backend=embedded")


class GameSource:
    """The one pysc2-style env an env class wraps, given as that env (kept) or as a :data:`Factory`
    (built at the first reset and, with ``rebuild_on_seed``, again at every seeded reset, since the
    engine takes its seed at construction). Shared by ``MinigameEnv`` and ``SC2LEEnv``."""

    def _init_source(self, sc2_env: Any, rebuild_on_seed: bool) -> bool:
        """Keep ``sc2_env`` (an env or a factory); True where it is an env."""
        is_env = hasattr(sc2_env, "step") and hasattr(sc2_env, "observation_spec")
        self._factory: Factory | None = None if is_env else sc2_env
        self._env = sc2_env if is_env else None
        self.rebuild_on_seed = bool(rebuild_on_seed)
        return is_env

    def _build_for(self, seed: int | None) -> bool:
        """(Re)build the env from the factory where a reset with ``seed`` needs it; True where it did."""
        if self._factory is None or not (self._env is None or (seed is not None and self.rebuild_on_seed)):
            return False
        if self._env is not None:
            self._env.close()
        self._env = self._factory(seed)
        return True

    def close(self):
        if self._env is not None:
            self._env.close()
            if self._factory is not None:
                self._env = None


class SC2NotFoundError(FileNotFoundError):
    """The real StarCraft II (or one of its maps) is not installed; the message says how to fix it."""


def embedded(map_name: str, screen_size: int = 64, minimap_size: int = 64, step_mul: int = 8,
             game_steps_per_episode: int | None = None, use_feature_units: bool = False) -> Factory:
    """Factory of the embedded engine's ``EmbeddedSC2Env`` (no game binary needed)."""
    get_map(map_name)  # unknown map: ValueError listing the known ones, now rather than at reset

    def make(random_seed=None):
        return make_env(map_name, screen_size=screen_size, minimap_size=minimap_size, step_mul=step_mul,
                        random_seed=random_seed, use_feature_units=use_feature_units,
                        game_steps_per_episode=game_steps_per_episode)

    return make


def check_game(map_name: str) -> str:
    """The installed map's path; :class:`SC2NotFoundError` (one line) when game or map is missing."""
    pysc2_compat.ensure_absl_flags()
    try:
        map_path = maps.get(map_name).path
    except maps.lib.NoMapError:
        raise SC2NotFoundError(f"env.backend=sc2: pysc2 knows no map {map_name!r} (ComplexDomain exists "
                               f"only in the embedded engine); use env.backend=embedded") from None
    where = os.environ.get("SC2PATH", "the default location (~/StarCraftII on Linux)")
    try:
        run_config = run_configs.get()
    except (OSError, sc_process.SC2LaunchError) as e:
        raise SC2NotFoundError(f"env.backend=sc2: StarCraft II not found at {where} "
                               f"({type(e).__name__}: {e}); {FIX}") from None
    full = os.path.join(run_config.data_dir, "Maps", map_path)
    if not os.path.exists(full):
        raise SC2NotFoundError(f"env.backend=sc2: map file {full} is missing; {FIX}")
    return full


def sc2(map_name: str, screen_size: int = 64, minimap_size: int = 64, step_mul: int = 8,
        game_steps_per_episode: int | None = None, use_feature_units: bool = False,
        env_class: str | type | None = None) -> Factory:
    """Factory of pysc2's real ``SC2Env`` (one Terran agent, feature layers of the given sizes).

    ``env_class`` replaces ``SC2Env`` (a class or its dotted path, e.g.
    ``pysc2.env.mock_sc2_env.SC2TestEnv`` to test this path without the game); the installation
    check runs only for the real class.
    """
    pysc2_compat.ensure_absl_flags()
    from pysc2.env import sc2_env  # here: it costs ~0.6 s to import, which only the real game's path pays

    cls = get_class(env_class) if isinstance(env_class, str) else (env_class or sc2_env.SC2Env)
    if cls is sc2_env.SC2Env:
        check_game(map_name)
    aif = sc2_env.AgentInterfaceFormat(
        feature_dimensions=sc2_env.Dimensions(screen=screen_size, minimap=minimap_size),
        use_feature_units=use_feature_units)

    def make(random_seed=None):
        return cls(map_name=map_name, players=[sc2_env.Agent(sc2_env.Race.terran)],
                   agent_interface_format=aif, step_mul=step_mul,
                   game_steps_per_episode=game_steps_per_episode, random_seed=random_seed)

    return make


BACKENDS = {"embedded": embedded, "sc2": sc2}
