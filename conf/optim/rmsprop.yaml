# torch.optim.RMSprop as a partial; defaults in sc2hrl/config/schemas.py (RMSpropConfig: lr 1e-4,
# alpha 0.95, eps 0.01).
defaults:
  - base_rmsprop
