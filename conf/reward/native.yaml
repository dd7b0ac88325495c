# Use the env's own reward.
_target_: sc2hrl.envs.wrappers.identity
_partial_: true
