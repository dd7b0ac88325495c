"""Wiring: envs, agents (``instantiate`` of ``_target_`` trees) and skills from run directories."""
