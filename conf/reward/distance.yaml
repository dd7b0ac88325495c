# The report's grid-agent reward: score - weight * |army - target| / D each step (D: the
# playable rectangle's diagonal in pixels). See docs/envs.md, "Rewards".
_target_: sc2hrl.envs.rewards.distance
_partial_: true
weight: 1.0
