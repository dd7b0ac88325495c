_target_: torch.optim.Adam
_partial_: true
lr: 1.0e-4
eps: 1.0e-8
fused: true   # one C++ kernel per step (CPU needs torch >= 2.4; DQNPolicy falls back to foreach where unsupported)
