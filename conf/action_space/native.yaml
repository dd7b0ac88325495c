# Use the env's own discrete actions (the toy problems' normalised 3-action space).
_target_: sc2hrl.envs.parts.identity
_partial_: true
