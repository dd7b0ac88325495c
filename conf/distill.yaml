# python distill.py skills=[<run>,<run>,...] [student=<distill run>] [distill.steps=20000 ...]
# Every default (checkpoint, network.*, distill.*, seed, device, ...) lives in the schema
# sc2hrl/config/distill_schema.py (DistillConfig, StudentConfig, DistillSection), documented
# field by field; the optimiser is the `optim` group (Adam at lr 1e-3 here).
defaults:
  - distill_schema
  - optim: adam
  - _self_

skills: ???          # teacher run directories (same env.observation shape: the trunk is shared)
optim:
  lr: 1.0e-3

hydra:
  run:  # rerun a killed distillation with the same hydra.run.dir: it continues where it stopped
    dir: outputs/distill/${now:%Y-%m-%d}/${now:%H-%M-%S}
  output_subdir: ${sc2hrl.hydra_subdir:null,${hydra.run.dir}}   # never over a run's saved config
  job:
    chdir: false
