# The report's epsilon: end + (start - end) * exp(-steps / decay) (schemas.py: ExponentialScheduleConfig:
# start 0.95, end 0.01, decay 40000). schedule.decay=20000, ...
defaults:
  - base_exponential
