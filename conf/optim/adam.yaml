# torch.optim.Adam as a partial (the policy module passes the parameters); defaults in
# sc2hrl/config/schemas.py (AdamConfig: lr 1e-4, eps 1e-8, fused).
defaults:
  - base_adam
