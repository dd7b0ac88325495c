# Linear epsilon from start to end over `decay` env steps, then constant (SB3, CleanRL)
# (schemas.py: LinearScheduleConfig: start 1.0, end 0.05, decay 10000).
defaults:
  - base_linear
