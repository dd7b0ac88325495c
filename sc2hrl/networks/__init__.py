"""Q networks, built from config with ``in_shape`` and ``n_actions`` passed at call time."""

from sc2hrl.networks.conv import ReportConvNet
from sc2hrl.networks.fully_conv import FullyConv
from sc2hrl.networks.mlp import MLP
from sc2hrl.networks.small_conv import SmallConv

__all__ = ["MLP", "FullyConv", "ReportConvNet", "SmallConv"]
