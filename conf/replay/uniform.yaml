# ReplayBuffer: whole transitions, sampled uniformly (sc2hrl/config/schemas.py: UniformReplayConfig
# holds the defaults, capacity 100000, float32). replay.capacity=..., replay.obs_dtype=uint8.
defaults:
  - base_uniform
