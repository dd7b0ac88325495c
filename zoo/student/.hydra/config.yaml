skills:
- zoo/skill_beacon
- zoo/skill_shards
- zoo/skill_roaches
student: null
checkpoint: best
network:
  kind: fully_conv
  channels:
  - 16
  - 30
  kernels:
  - 5
  - 3
  hidden:
  - 256
  input_scale: 1.0
optim:
  _target_: torch.optim.Adam
  _partial_: true
  lr: 0.001
  eps: 1.0e-08
  fused: true
distill:
  loss: kl
  tau: 0.01
  states_per_teacher: 20000
  collect_epsilon: 0.05
  steps: 20000
  batch_size: 128
  switch_every: 1
  save_every: 1000
  primitive_head: false
  freeze_trunk: false
  rehearse: false
  test_episodes: 100
  batched_tests: true
  agreement_states: 2000
seed: 0
device: auto
num_threads: 1
engine_kernel: auto
progress: false
