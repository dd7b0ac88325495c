"""Loops: training, the one rollout (evaluation, GIFs, distillation), distillation, the pysc2 adapter."""
