# The game's own score change per step (also what info["score"] logs).
_target_: sc2hrl.envs.rewards.sparse
_partial_: true
