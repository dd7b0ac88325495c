# @package _global_
# The complex domain's flat PPO baseline over the skills' own primitive action: attack-move the army to
# any cell of the skills' 20 x 20 grid (spatial logits of a narrow FullyConv) on the 20 x 20 view of
# experiment=hdrln_flat_grid, with the same env-step budget: 64 batched worlds, rollouts of 32, one epoch
# of 4 minibatches (experiment=ablations/ppo_complex's), learning rate, entropy bonus, clip range and GAE
# lambda the best of a 12-trial study of our sweeper on validation episodes
# (benchmarks/results/sweep_ppo_complex/). benchmarks/hierarchy.py's `flat_ppo`.
#   python train.py experiment=hdrln_flat_ppo
defaults:
  - override /env: complex_domain
  - override /agent: ppo
  - override /action_space: grid20
  - override /reward: sparse
  - _self_
env:
  observation:
    height: 20
    width: 20
  num_envs: 64
  batched: true
action_space:
  function: Attack_screen   # an attack-move reaches a beacon or a shard as a move does, and fights on the way
network:
  kind: fully_conv
  channels: [8, 16]
  kernels: [5, 3]
  grid: [20, 20]
agent:
  rollout_steps: 32
  epochs: 1
  minibatches: 4
  gamma: 0.99
  entropy_coef: 0.00022415019992766134   # the study's best trial (8), as it ran
  clip: 0.22249517013206804
  gae_lambda: 0.8518455250532434
optim:
  lr: 0.002245793693308044
train:
  episodes: 100000
  max_steps: 200000
  model_save_period: 320
num_threads: 2
