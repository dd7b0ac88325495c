# The report's compass-agent reward: score + weight * (distance travelled towards the target
# this step) / D. Potential-based: it does not change the optimal policy.
_target_: sc2hrl.envs.rewards.diff
_partial_: true
weight: 1.0
