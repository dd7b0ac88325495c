# @package _global_
# The agent for any minigame: SC2LE's FullyConv over pysc2's full action space (a function among those
# available and its arguments), learned by PPO from the game's score alone: no expert, no map-specific
# channel or flag. 64 batched worlds, a 16 x 16 screen (Reaver's), Reaver's entropy weight; tests sample the policy.
#   python train.py experiment=sc2le env=<map>    # move2beacon, collect_mineral_shards, build_marines, ...
defaults:
  - override /env: move2beacon
  - override /network: sc2le
  - override /action_space: pysc2
  - override /reward: native
  - override /agent: ppo
  - _self_
env:
  screen_size: 16
  num_envs: 64
  batched: true
agent:
  rollout_steps: 32
  epochs: 2
  minibatches: 4
  gamma: 0.99
  gae_lambda: 0.95
  clip: 0.2
  value_coef: 0.5
  entropy_coef: 0.001
  max_grad_norm: 0.5
  sample_in_eval: true   # tests sample the policy, as SC2LE's and Reaver's do
optim:
  lr: 2.0e-3   # chosen on the periodic (validation) evaluations of MoveToBeacon, seed 0: 20.7 at 230k env steps; 5e-4: 1.0
train:
  episodes: 1000000
  max_steps: 5000000
  model_save_period: 500
eval:
  every_episodes: 640
  episodes: 20
  num_envs: 4
