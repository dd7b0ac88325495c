# python train.py [group=option ...] [key=value ...]     (python train.py --help lists them)
defaults:
  - train_schema
  - _self_
  - env: cartpole
  - network: mlp
  - optim: adam
  - action_space: native
  - reward: native
  - agent: dqn          # after the groups an agent preset may override (agent=compass sets its net)
  - optional experiment: null   # last: an experiment file overrides everything above

seed: 0            # seeds python, numpy, torch, the envs and the replay sampler
device: auto       # auto | cpu | cuda | cuda:N
num_threads: 1     # torch CPU threads (1 is fastest for small nets beside the env loop; 0: torch default)
resume: null       # a run directory to continue (python train.py resume=outputs/...)

train:
  episodes: 3000           # the report's EPISODES
  max_steps: null          # or stop after this many env steps
  model_save_period: 50    # checkpoint every N episodes, plus at the end and on Ctrl-C/SIGTERM
  keep_checkpoints: 0      # 0 keeps every periodic checkpoint (evaluate.py checkpoint=all uses them)
  save_replay: false       # put the replay in checkpoints (exact resume; big for screens)
  progress: null           # null: a progress bar only when stderr is a terminal

eval:
  every_episodes: 0        # greedy evaluation every N training episodes (0: off)
  episodes: 10
  num_envs: 8
  stop_above: null         # stop training once an evaluation's mean return reaches this

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false
