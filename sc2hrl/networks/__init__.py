"""Q networks, built from config with ``in_shape`` and ``n_actions`` passed at call time."""

from sc2hrl.networks.conv import ReportConvNet
from sc2hrl.networks.mlp import MLP

__all__ = ["MLP", "ReportConvNet"]
