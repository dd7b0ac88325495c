# @package _global_
# A skill for the hierarchical agent: DefeatRoaches with the skill observation (own units and the
# enemies only, 20 x 20), FullyConv Q map over a 20 x 20 grid of Attack_screen, the game's reward
# (+10 per roach, -1 per marine); 250 episodes: about 10k env steps like the other skills, since
# the squad often dies within 50 steps.
#   python train.py experiment=ablations/skill_roaches
defaults:
  - override /env: defeat_roaches
  - override /agent: grid
  - override /action_space: grid20
  - override /reward: sparse
env:
  observation:
    _target_: sc2hrl.envs.objectives.ObjectiveChannels
    objective: enemies
    height: 20
    width: 20
    hp_levels: 0            # the objective's hit points in this many levels (0: no such channel)
    army_reach: 0           # a channel of every cell's closeness to the army's centre (0: none)
action_space:
  function: Attack_screen
agent:
  batch_size: 64
  learning_starts: 500
  train_frequency: 2
  target_update_period: 250
  target_update_unit: steps
  policy:
    gamma: 0.9
schedule:
  decay: 2000
replay:
  capacity: 20000
optim:
  lr: 1.0e-3
train:
  episodes: 250
  model_save_period: 50
eval:
  every_episodes: 50
  episodes: 10
  num_envs: 4
