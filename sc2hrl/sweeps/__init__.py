"""Sweeps: the Optuna trial a training job reports to, and multi-seed aggregation."""
