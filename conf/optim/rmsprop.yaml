_target_: torch.optim.RMSprop
_partial_: true
lr: 1.0e-4
alpha: 0.95
eps: 0.01
