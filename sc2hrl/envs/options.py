"""The ``action_space`` config options: ``_partial_`` callables ``env -> env`` that build an action
space (``sc2hrl.envs.action_spaces``, ``sc2hrl.envs.target_actions``) from its keys and install it
into the MinigameEnv (or the batched core) under ``env``.

What the agent sees beside the actions' effect (the mark of the last command, the unit in turn, the
weapons' readiness) is ``env.channels`` (``sc2hrl.envs.channels``), not a key here.
"""

from __future__ import annotations

from collections.abc import Sequence

from sc2hrl.envs.action_spaces import ActionSpace, CompassActions, GridActions, ScreenActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.minigame import MinigameEnv
from sc2hrl.envs.minigame_schema import MinigameEnvConfig
from sc2hrl.envs.parts import install_part
from sc2hrl.envs.sc2le import MINIMAP_DEFAULT, SCREEN_DEFAULT, BatchedSC2LEEnv, Interface, SC2LEEnv
from sc2hrl.envs.target_actions import TargetActions


def install(env, part: ActionSpace, per_unit: bool = False, mask_own_cell: bool = False,
            mask_off_objective: bool = False):
    """Install ``part`` into the MinigameEnv under ``env`` (wrappers included), with how its commands
    reach the units (``per_unit``) and the masks it asks for (read from the observation once the
    channels are in place: ``sc2hrl.envs.view.see``)."""
    part.per_unit, part.mask_own_cell, part.mask_off_objective = bool(per_unit), bool(mask_own_cell), \
        bool(mask_off_objective)
    if part.per_unit and part.mask_off_objective:
        raise ValueError("action_space.mask_off_objective masks the army's clicks; with per_unit=true: not supported")
    return install_part(env, "set_action_space", "action_space", part)


def compass(env, length: float = 8.0, function: str = "Move_screen", directions: int = 4,
            per_unit: bool = False, mask_own_cell: bool = False):
    """``action_space=compass``: :class:`CompassActions` (``directions`` 4 or 8; ``per_unit``: the
    own units take turns, each move from the unit in turn)."""
    return install(env, CompassActions(length, function, directions), per_unit, mask_own_cell)


def grid(env, rows: int = 64, cols: int = 84, function: str = "Move_screen", noop: bool = False,
         per_unit: bool = False, mask_own_cell: bool = False, retreat: bool = False,
         retreat_length: float = 8.0, mask_off_objective: bool = False, snap_to_enemy: bool = False):
    """``action_space=grid`` / ``grid20``: :class:`GridActions` (``noop``: one more action, no command;
    ``retreat``: one more, the step back away from the enemies, ``retreat_length`` pixels;
    ``per_unit``: each step commands one own unit in turn (``env.channels=[turn]`` shows which);
    ``mask_own_cell``: the cell of the unit in turn is not an allowed action (without ``per_unit``: no
    cell that holds an own unit is); ``mask_off_objective``: only the cells that hold the objective (its
    channel in ``ObjectiveChannels``: a shard, a roach) and the actions without a cell are allowed, all
    where none is in sight; ``snap_to_enemy`` (Attack_screen): a click lands on the enemy pixel nearest
    to its cell's centre, within a cell, ``GridActions``' ``snap``)."""
    part = GridActions(rows, cols, function, noop, retreat, retreat_length, snap_to_enemy)
    return install(env, part, per_unit, mask_own_cell, mask_off_objective)


def screen(env, function: str = "Move_screen", per_unit: bool = False, mask_own_cell: bool = False,
           mask_off_objective: bool = False):
    """``action_space=screen``: :class:`ScreenActions` (the keys as in :func:`grid`)."""
    return install(env, ScreenActions(function), per_unit, mask_own_cell, mask_off_objective)


def targets(env, functions: Sequence[str] = ("Move_screen", "Attack_screen"), unit_commands: bool = False):
    """``action_space=targets``: :class:`TargetActions` (``unit_commands``: and each command for the
    unit in turn alone)."""
    return install(env, TargetActions(functions, unit_commands))


def pysc2(env, screen_features: Sequence[str] = SCREEN_DEFAULT, minimap_features: Sequence[str] = MINIMAP_DEFAULT):
    """``action_space=pysc2``: pysc2's full action space over SC2LE's observation (``sc2hrl.envs.sc2le``):
    the minigame env's pysc2 env (or its batched core) with :class:`Interface`'s observation of the
    ``screen_features`` and ``minimap_features`` and its function-and-arguments actions. The
    ``env.observation`` part and ``env.channels`` do not apply."""
    base = env.unwrapped if hasattr(env, "unwrapped") else env
    if isinstance(base, BatchedMinigameEnv):
        interface = Interface(base.geometry.size, screen_features, minimap_features)
        return BatchedSC2LEEnv(base.world, interface, minimap_size=MinigameEnvConfig.minimap_size)
    if isinstance(base, MinigameEnv):
        interface = Interface(base.geometry.size, screen_features, minimap_features)
        source = base._factory if base._factory is not None else base.sc2_env
        return SC2LEEnv(source, interface, rebuild_on_seed=base.rebuild_on_seed, render_mode=base.render_mode)
    raise ValueError(f"action_space=pysc2 needs a minigame env (env=move2beacon, ...), got {type(base).__name__}")
