# @package _global_
# The roach skill from demonstrations whose Attack_screen clicks land on the roach: experiment=ablations/skill_roaches_dqfd
# with action_space.snap_to_enemy (a click lands on the enemy pixel nearest to its cell's centre, within a cell;
# a skill keeps it wherever it acts, since it reads only the screen). Measured with 16 hit-point levels
# (benchmarks/minigame_learning.py's task dr_dqn_fast_combat_dqfd_hp16_snap_ev100; the hierarchy passes the levels
# to all its skills alike, so they are not set here). best.pt is chosen on 100 evaluation episodes, not 20: the
# evaluations are flat from 50,000 env steps on, and with 20 episodes the best of ten is mostly the luckiest
# (38.93 / worst 38.40 on 3 seeds; 37.45 / 36.65 with 20, task dr_dqn_fast_combat_dqfd_hp16_snap): about 17-20 min
# on 2 cores.
#   python train.py experiment=ablations/skill_roaches_snap env.observation.hp_levels=16
defaults:
  - /experiment/ablations/skill_roaches_dqfd
  - _self_
action_space:
  snap_to_enemy: true
eval:
  episodes: 100
