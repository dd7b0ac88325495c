# @package _global_
# The complex domain's flat baseline: the HDRLN controller with no skills, i.e. a DQN over the
# same 4 compass attack-moves, same network, hyperparameters and budget as the hierarchical runs.
#   python train.py experiment=ablations/hdrln_flat            (benchmarks/hierarchy.py runs all hdrln_*)
# 200,000 env steps on 32 worlds of the batched engine core (about 10 min on 2 cores); the
# controller's schedule, replay ratio and target period are set for that budget.
defaults:
  - override /env: complex_domain
  - override /agent: hdrln
env:
  observation:
    height: 32
    width: 32
  num_envs: 32
  batched: true
agent:
  skills:
    kind: none
  learning_starts: 5000
  train_frequency: 16        # env steps over all worlds per update of batch 64 (4 samples per env step)
  target_update_period: 2000  # env steps
schedule:
  decay: 50000               # epsilon 0.95 -> 0.05 linearly over the first quarter of the budget
replay:
  capacity: 100000
num_threads: 2
train:
  episodes: 100000
  max_steps: 200000          # the same env-step budget for every hdrln_* experiment
  model_save_period: 320
eval:
  num_envs: 8
