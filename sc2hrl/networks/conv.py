"""The 2019 report's convolutional Q network for screen observations."""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn


class ReportConvNet(nn.Module):
    """conv 32@13x13 s1, conv 64@5x5 s2, conv 128@3x3 s1 (no padding, ReLU, each + 2x2 max-pool),
    FC 256, FC 512 (ReLU, dropout 0.5), output ``n_actions``.

    ``softmax_output`` reproduces the report's softmax on the Q output; it bounds Q values to
    (0, 1), which is wrong for unbounded returns, so it is off by default.
    """

    def __init__(self, in_shape: Sequence[int], n_actions: int, dropout: float = 0.5,
                 softmax_output: bool = False):
        super().__init__()
        if len(in_shape) == 2:
            in_shape = (1, *in_shape)
        c, h, w = in_shape
        self.features = nn.Sequential(
            nn.Conv2d(c, 32, 13), nn.ReLU(), nn.MaxPool2d(2),
            nn.Conv2d(32, 64, 5, stride=2), nn.ReLU(), nn.MaxPool2d(2),
            nn.Conv2d(64, 128, 3), nn.ReLU(), nn.MaxPool2d(2),
            nn.Flatten(),
        )
        with torch.no_grad():
            try:
                flat = self.features(torch.zeros(1, c, h, w)).shape[1]
            except RuntimeError as e:
                raise ValueError(f"network: ReportConvNet needs a larger input than {tuple(in_shape)} "
                                 f"(at least about 52x52)") from e
        self.head = nn.Sequential(
            nn.Linear(flat, 256), nn.ReLU(), nn.Dropout(dropout),
            nn.Linear(256, 512), nn.ReLU(), nn.Dropout(dropout),
            nn.Linear(512, n_actions),
        )
        self.in_channels = c
        self.softmax_output = bool(softmax_output)

    def forward(self, x):
        if x.dim() == 3:  # (batch, H, W) single-layer screens
            x = x.unsqueeze(1)
        q = self.head(self.features(x))
        return torch.softmax(q, dim=1) if self.softmax_output else q
