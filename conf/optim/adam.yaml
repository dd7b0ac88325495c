_target_: torch.optim.Adam
_partial_: true
lr: 1.0e-4
eps: 1.0e-8
foreach: true   # multi-tensor update: fewer kernel launches per step
