"""Replay, schedules and the DQN policy module (no env or Hydra knowledge)."""

from sc2hrl.learning.dqn import DQNPolicy
from sc2hrl.learning.frame_replay import FrameReplayBuffer
from sc2hrl.learning.replay import Batch, ReplayBuffer
from sc2hrl.learning.schedules import SCHEDULES, ExponentialEpsilon, LinearEpsilon

__all__ = ["Batch", "DQNPolicy", "ExponentialEpsilon", "FrameReplayBuffer",
           "LinearEpsilon", "ReplayBuffer", "SCHEDULES"]
