# python evaluate.py run=<run dir> [episodes=100] [checkpoint=latest|best|all|ep_000050.pt] [gif=3]
# Every default (episodes, checkpoint, num_envs, seed, gif, device, ...) lives in the schema
# sc2hrl/config/schemas.py (EvaluateConfig), documented field by field.
defaults:
  - evaluate_schema
  - _self_

run: ???           # the training run directory (its .hydra/config.yaml rebuilds the setup)

hydra:
  run:
    dir: outputs/evaluations/${now:%Y-%m-%d}/${now:%H-%M-%S}
  job:
    chdir: false
