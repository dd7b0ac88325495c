# python train.py [group=option ...] [key=value ...]     (python train.py --help lists them)
defaults:
  - train_schema
  - _self_
  - env: cartpole
  - network: mlp
  - optim: adam
  - action_space: native
  - reward: native
  - replay: uniform
  - schedule: exponential
  - agent: dqn          # after the groups an agent preset may override (agent=compass sets its net)
  - experiment: null   # last: an experiment file overrides everything above (a misspelt name fails)

# Every default (seed, device, num_threads, resume, train.*, eval.*) lives in the schema
# sc2hrl/config/schemas.py (TrainConfig, TrainSection, EvalSection), documented field by field;
# `python train.py --help` shows the composed values.

hydra:
  run:  # a resume runs in the resumed directory (sc2hrl/config/run_config.py: register_resolvers)
    dir: ${sc2hrl.run_dir:${resume},outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}}
  # Hydra's .hydra/ files only where no run is yet: a run's saved config is never overwritten
  output_subdir: ${sc2hrl.hydra_subdir:${resume},${hydra.run.dir}}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false
