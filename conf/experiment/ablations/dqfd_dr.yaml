# @package _global_
# DefeatRoaches learned from demonstrations (DQfD, Hester et al. 2018) at speed: experiment=ablations/dqn_fast_dr
# (64 batched worlds, FullyConv [8, 16] over a 20 x 20 Attack_screen grid) with
#   - reward=combat: damage dealt and taken at the game's exchange rate (the score stays the game's);
#   - the grid's no-op (the squad keeps its order) and the order channel (the observation marks where
#     the last command went), so a policy can keep one roach as its target and see which one;
#   - the report's supervised mode: env.expert (FocusFireExpert, the weakest roach) plays the first
#     1280 episodes (20 per world), and DQfD's large-margin loss on those transitions makes the greedy
#     action the expert's where the demonstrations reach; a replay large enough to keep them all;
#   - the roaches' hit points in a third observation channel (env.observation.hp_levels: 4), so the
#     weakest roach the expert clicks can be told from the others: 32.92 / worst 32.35 on 3 seeds
#     against 30.48 / 30.30 on 2 without it.
# Same as benchmarks/minigame_learning.py's task dr_dqn_fast_combat_order_dqfd_hp
# (benchmarks/results/minigame_learning/notes.md):
# about 12 min for 500,000 env steps on 2 cores.
#   python train.py experiment=ablations/dqfd_dr
defaults:
  - /experiment/ablations/dqn_fast_dr
  - override /reward: combat
  - _self_
env:
  observation:
    hp_levels: 4
  channels: [order]
action_space:
  noop: true
agent:
  supervised_episodes: 1280
  policy:
    margin: 0.8
replay:
  capacity: 500000
train:
  max_steps: 500000
