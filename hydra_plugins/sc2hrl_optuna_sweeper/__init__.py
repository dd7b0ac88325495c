"""Optuna sweeper for Hydra 1.3 on current Optuna: persistent, pruning, multi-process studies.

Select it with ``hydra/sweeper=optuna``; see docs/sweeps.md. ``hydra_plugins/`` itself is a
namespace package (no ``__init__.py``), which is how Hydra finds this plugin.
"""
