"""sc2hrl: (hierarchical) deep RL on StarCraft II minigames and gymnasium toy problems."""

# Must run before anything imports protobuf (TensorBoard, pysc2): see pysc2_compat.
from sc2hrl import pysc2_compat as _pysc2_compat  # noqa: F401

__version__ = "0.1.0"
