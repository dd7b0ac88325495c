# python distill.py skills=[<run dir>,<run dir>,...] [student=<distill run dir>] [distill.loss=kl|nll|mse]
# Distils trained minigame runs (the teachers) into one student with a shared trunk and one head
# per teacher; student=<run> grows an existing student by one head per new skill.
defaults:
  - distill_schema
  - _self_

skills: ???          # teacher run directories (same env.observation shape: the trunk is shared)
student: null        # an existing distill.py run to grow
checkpoint: best     # the teachers' checkpoint (best, else latest)
seed: 0
device: auto
num_threads: 1
progress: null       # null: a progress bar only when stderr is a terminal

network:
  kind: fully_conv   # fully_conv: a 1x1 conv head per skill (grid teachers) | mlp: a linear head
  channels: [16, 30]  # with three heads: 0.32 of three FullyConv [16, 32] teachers' parameters
  kernels: [5, 3]
  hidden: [256]
  input_scale: 1.0

distill:
  loss: kl           # kl (at temperature tau) | nll | mse
  tau: 0.01
  states_per_teacher: 20000
  collect_epsilon: 0.05
  steps: 10000      # 3000 left the shards head at 0.80 of its teacher, 10000 at 0.92 (benchmarks/results)
  batch_size: 128
  lr: 1.0e-3
  freeze_trunk: false
  test_episodes: 20
  agreement_states: 2000

hydra:
  run:
    dir: outputs/distill/${now:%Y-%m-%d}/${now:%H-%M-%S}
  job:
    chdir: false
