# @package _global_
# The 2019 report's Pendulum run, its appendix Table 1 (the toy problems; FACTS section 1): gamma 0.99,
# batch 128, lr 1e-4, eps 0.95 -> 0.01 decay 40000, target period 5 episodes, save period 50,
# replay 2e6, 3000 episodes, 50 test episodes every 300; its small MLP on the normalised 3-action
# toy problem with the 1500-step limit. The learning rule: experiment=report/dqn. Test the best
# model on 1000 episodes as the report did:
#   python evaluate.py run=<run dir> checkpoint=best episodes=1000
# Where Table 1 is silent: learning_starts 1000 (our default; the report does not say when
# learning begins), the MLP's width (network=mlp: 2 x 128; the report says "a small MLP").
defaults:
  - /experiment/report/dqn
  - override /env: pendulum
  - override /agent: dqn
  - override /network: mlp
  - _self_
agent:
  batch_size: 128
  target_update_period: 5
  policy:
    gamma: 0.99
schedule:
  start: 0.95
  end: 0.01
  decay: 40000
replay:
  capacity: 2000000
optim:
  lr: 1.0e-4
train:
  episodes: 3000
  model_save_period: 50
eval:
  every_episodes: 300
  episodes: 50
