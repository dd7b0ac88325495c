# Use the env's own reward.
_target_: sc2hrl.envs.parts.identity
_partial_: true
