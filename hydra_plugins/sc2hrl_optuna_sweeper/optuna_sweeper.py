"""The Hydra Sweeper plugin class (``hydra/sweeper=optuna``); the work is in ``_impl``.

Hydra imports every module of every ``hydra_plugins`` package when it scans for plugins, so this
module stays light: Optuna is imported only when the sweeper is built.
"""

import sys
from typing import Any

from hydra.plugins.sweeper import Sweeper
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig


class OptunaSweeper(Sweeper):
    """Ask Optuna for trials, launch them as Hydra jobs, tell Optuna how they ended."""

    def __init__(self, **settings: Any) -> None:
        from ._impl import OptunaSweeperImpl  # here: it imports optuna, which only a sweep needs

        self.sweeper = OptunaSweeperImpl(**settings)

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        """Build the launcher for the trials (Hydra calls this before ``sweep``)."""
        self.sweeper.setup(hydra_context=hydra_context, task_function=task_function, config=config)

    def sweep(self, arguments: list[str]) -> Any | None:
        """Run the study until ``n_trials`` trials are spent; ``arguments`` extend ``params``."""
        from ._impl import SweepError

        try:
            return self.sweeper.sweep(arguments)
        except SweepError as e:  # nothing ran: one line, as train.py's own setup errors
            print(f"error: {e}", file=sys.stderr)
            sys.exit(2)
