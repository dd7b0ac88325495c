"""Observation channels: what the agent sees beyond the observation part (``env.channels``).

``env.channels`` lists them in the order their planes follow the observation, each by name or as
``{name: ..., <option>: ...}``::

    env.channels=[order]                                  # the cell of the last command
    env.channels=[weapon,target]                          # DefeatRoaches' kiting agent
    env.channels=[{name:turn_distance,reach:12}]          # per-unit control, closeness planes

A new channel: a :class:`~sc2hrl.envs.channels.base.Channel` subclass in a file of this package and
its line in :data:`CHANNELS`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from sc2hrl.envs.channels.base import (
    AgentView,
    Channel,
    VectorAgentView,
    agent_view,
    draw_pixel,
    with_channels,
)
from sc2hrl.envs.channels.order import OrderChannel
from sc2hrl.envs.channels.target import TargetChannel
from sc2hrl.envs.channels.turn import TurnChannel, TurnDistanceChannel, TurnMarks
from sc2hrl.envs.channels.weapon import WeaponChannel

CHANNELS: dict[str, type[Channel]] = {
    "order": OrderChannel,
    "target": TargetChannel,
    "weapon": WeaponChannel,
    "turn": TurnChannel,
    "turn_distance": TurnDistanceChannel,
}
TURN = ("turn", "turn_distance")  # the channels of the unit in turn (a per-unit skill computes them itself)


def spec(entry: Any) -> tuple[str, dict]:
    """``(name, options)`` of one ``env.channels`` entry: a name, or a mapping with ``name``."""
    if isinstance(entry, Mapping):
        options = {str(k): v for k, v in entry.items()}
        name = options.pop("name", None)
    else:
        name, options = entry, {}
    name = str(getattr(name, "value", name))
    if name not in CHANNELS:
        raise ValueError(f"env.channels: unknown channel {name!r}, choose from {sorted(CHANNELS)}")
    return name, options


def names(entries: Sequence[Any] | None) -> list[str]:
    """The channel names of ``env.channels`` entries, in order."""
    return [spec(e)[0] for e in entries or ()]


def build(entries: Sequence[Any] | None, base, num_worlds: int) -> list[Channel]:
    """The channels of ``env.channels`` entries over the env base ``base`` (one error line per bad one)."""
    out = []
    for entry in entries or ():
        name, options = spec(entry)
        if names(entries).count(name) > 1:
            raise ValueError(f"env.channels names {name!r} twice")
        try:
            out.append(CHANNELS[name](base, num_worlds, **options))
        except TypeError as e:
            raise ValueError(f"env.channels: {name}: {e}") from None
    if sum(n in TURN for n in names(entries)) > 1:
        raise ValueError("env.channels: turn and turn_distance mark the same unit: choose one")
    return out


__all__ = ["CHANNELS", "TURN", "AgentView", "Channel", "TurnMarks", "VectorAgentView", "agent_view", "build",
           "draw_pixel", "names", "spec", "with_channels"]
