# DQN (sc2hrl.agents.dqn.DQNAgent.from_spec) with the report's toy-problem hyperparameters
# (FACTS: appendix) and Double DQN on. Every default lives in sc2hrl/config/schemas.py
# (DQNAgentConfig, DQNPolicyConfig); its exploration is the `schedule` group, its memory the
# `replay` group:  python train.py agent.batch_size=64 agent.policy.gamma=0.9 schedule.decay=20000
defaults:
  - base_dqn
