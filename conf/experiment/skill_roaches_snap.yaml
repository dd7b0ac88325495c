# @package _global_
# The roach skill from demonstrations whose Attack_screen clicks land on the roach: experiment=skill_roaches_dqfd
# with action_space.snap_to_enemy (a click lands on the enemy pixel nearest to its cell's centre, within a cell;
# a skill keeps it wherever it acts, since it reads only the screen). Measured with 16 hit-point levels
# (benchmarks/minigame_learning.py's task dr_dqn_fast_combat_dqfd_hp16_snap; the hierarchy passes the levels to all
# its skills alike, so they are not set here): about 12 min on 2 cores.
#   python train.py experiment=skill_roaches_snap +env.observation.hp_levels=16
defaults:
  - skill_roaches_dqfd
  - _self_
action_space:
  snap_to_enemy: true
