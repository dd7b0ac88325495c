# @package _global_
# DefeatRoaches stutter-stepped, learned from demonstrations: experiment=ablations/dqfd_dr (64 batched worlds,
# FullyConv [8, 16], the 20 x 20 Attack_screen grid with its no-op and order channel, the roaches' hit
# points, reward=combat, DQfD's margin) at 4x the SC2LE's action rate (env.step_mul=2: 960 agent steps an
# episode), with
#   - the grid's retreat (action_space.retreat): one more action, Move_screen 8 px (3 world units) from
#     the squad's centre away from the roaches' centre, along the wall where that leaves the area;
#   - the weapon-ready channel (env.channels: weapon): the share of the marines whose weapon is
#     ready, from feature_units (env.use_feature_units for the façades that evaluate it);
#   - the target channel (env.channels: target): the cell of the roach the last Attack_screen click
#     landed on, followed as it walks, so the squad can click its target again after each step back
#     (35.79 / worst 33.30 on 3 seeds with it; seeds 0, 1: 37.04 / 34.77, without it 33.09 / 31.61);
#   - the snap (action_space.snap_to_enemy): a click lands on the roach pixel nearest to its cell's
#     centre, so the target channel follows that roach; and best.pt chosen on 100 evaluation episodes
#     (eval.episodes=100; a 20-episode mean of this agent, std ~50 per episode, errs by ~11):
#     47.41, 47.97 and 46.34 on 3 seeds (47.24 / worst 46.34; 27-28 min each);
#   - KiteExpert (benchmarks/dr_targeting.py's kite rule through this space: 61.91 on the
#     100 façade test seeds, benchmarks/results/experts/expert_levels.md)
#     playing the first 192 episodes (3 per world), kept in the replay.
# Same as benchmarks/minigame_learning.py's task dr_dqn_fast_kite_dqfd_target_snap_ev100
# (benchmarks/results/minigame_learning/notes.md).
#   python train.py experiment=ablations/dqfd_dr_kite
defaults:
  - /experiment/ablations/dqfd_dr
  - _self_
env:
  step_mul: 2
  use_feature_units: true
  channels: [order, weapon, target]
  expert:
    _target_: sc2hrl.agents.minigame_experts.KiteExpert
    target: kill_time       # or weakest: the roach it fires at (the fewest hit points per marine in range, or the fewest)
action_space:
  retreat: true
  snap_to_enemy: true
agent:
  supervised_episodes: 192
train:
  model_save_period: 128
eval:
  every_episodes: 128
  episodes: 100
