# python evaluate.py run=<run dir> [episodes=100] [checkpoint=latest|best|all|ep_000050.pt] [gif=3]
# Every default (episodes, checkpoint, num_envs, seed, gif, device, ...) lives in the schema
# sc2hrl/config/schemas.py (EvaluateConfig), documented field by field.
defaults:
  - evaluate_schema
  - override hydra/job_logging: stdout   # no log file: evaluate writes into the run it tests, nothing else
  - _self_

run: ???           # the training run directory (its .hydra/config.yaml rebuilds the setup)

hydra:
  run:  # <run>/evaluations/<time> (nowhere when run= is no run directory: one line, nothing written)
    dir: ${sc2hrl.eval_dir:${run},evaluations/${now:%Y-%m-%d_%H-%M-%S}}
  output_subdir: ${sc2hrl.eval_subdir:${run}}
  job:
    chdir: false
