# FrameReplayBuffer: each screen frame stored once (s' shared with the stream's next s), about
# half the memory of replay=uniform; uint8 by default (schemas.py: FrameReplayConfig).
defaults:
  - base_frames
