# python evaluate.py run=<run dir> [episodes=1000] [checkpoint=latest|best|all|ep_000050.pt]
defaults:
  - evaluate_schema
  - _self_

run: ???           # the training run directory (its .hydra/config.yaml rebuilds the setup)
episodes: 100      # test episodes per checkpoint
checkpoint: latest # latest | best | all | a file name in <run>/checkpoints
num_envs: 16       # envs stepped together (one batched forward pass per step)
seed: 12345        # test episode i is reset with seed + i
gif: 0             # save the first N test episodes (of the last checkpoint) as results/episode_000.gif ...
device: auto
num_threads: 1     # torch CPU threads (0: torch default)

hydra:
  run:
    dir: outputs/evaluations/${now:%Y-%m-%d}/${now:%H-%M-%S}
  job:
    chdir: false
