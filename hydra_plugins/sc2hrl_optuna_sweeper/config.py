"""Structured configs of the sweeper, its samplers and pruners, registered in Hydra's ConfigStore.

The layout follows Hydra's official optuna sweeper (``params``, ``direction``, ``n_trials``,
``n_jobs``, ``sampler``, ``study_name``, ``storage``) and adds ``pruner`` and a few switches.
"""

from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING


class Direction(Enum):
    """Whether the study minimizes or maximizes the task function's return value."""

    minimize = 1
    maximize = 2


@dataclass
class TPESamplerConfig:
    """https://optuna.readthedocs.io/en/stable/reference/samplers/generated/optuna.samplers.TPESampler.html"""

    _target_: str = "optuna.samplers.TPESampler"
    seed: int | None = None
    n_startup_trials: int = 10
    n_ei_candidates: int = 24
    multivariate: bool | None = None
    constant_liar: bool = True  # running trials count as bad guesses: parallel trials spread out


@dataclass
class RandomSamplerConfig:
    """https://optuna.readthedocs.io/en/stable/reference/samplers/generated/optuna.samplers.RandomSampler.html"""

    _target_: str = "optuna.samplers.RandomSampler"
    seed: int | None = None


@dataclass
class CmaEsSamplerConfig:
    """https://optuna.readthedocs.io/en/stable/reference/samplers/generated/optuna.samplers.CmaEsSampler.html"""

    _target_: str = "optuna.samplers.CmaEsSampler"
    seed: int | None = None
    sigma0: float | None = None
    n_startup_trials: int = 1
    consider_pruned_trials: bool = False
    restart_strategy: str | None = None
    use_separable_cma: bool = False
    warn_independent_sampling: bool = True


@dataclass
class NopPrunerConfig:
    """No pruning: every trial runs its full budget."""

    _target_: str = "optuna.pruners.NopPruner"


@dataclass
class MedianPrunerConfig:
    """Prune when the value at a step is worse than the median of earlier trials at that step."""

    _target_: str = "optuna.pruners.MedianPruner"
    n_startup_trials: int = 5  # trials that finish before anything is pruned
    n_warmup_steps: int = 0  # steps (as passed to trial.report) before a trial can be pruned
    interval_steps: int = 1
    n_min_trials: int = 1


@dataclass
class SuccessiveHalvingPrunerConfig:
    """Asynchronous successive halving; ``min_resource`` is in steps as passed to trial.report."""

    _target_: str = "optuna.pruners.SuccessiveHalvingPruner"
    min_resource: Any = "auto"
    reduction_factor: int = 4
    min_early_stopping_rate: int = 0
    bootstrap_count: int = 0


@dataclass
class HyperbandPrunerConfig:
    """Hyperband over successive-halving brackets; resources in steps as passed to trial.report."""

    _target_: str = "optuna.pruners.HyperbandPruner"
    min_resource: int = 1
    max_resource: Any = "auto"
    reduction_factor: int = 3
    bootstrap_count: int = 0


@dataclass
class OptunaSweeperConf:
    """``hydra/sweeper=optuna``: every field is documented in docs/sweeps.md."""

    _target_: str = "hydra_plugins.sc2hrl_optuna_sweeper.optuna_sweeper.OptunaSweeper"
    _recursive_: bool = False  # the sweeper builds sampler and pruner itself (seeds, storage)
    defaults: list[Any] = field(default_factory=lambda: [{"sampler": "tpe"}, {"pruner": "none"}])

    sampler: Any = MISSING
    pruner: Any = MISSING
    direction: Direction = Direction.maximize
    # null: sqlite:///<sweep dir>/optuna.db; any SQLAlchemy URL; journal:<path> for a journal file
    storage: str | None = None
    study_name: str = "${hydra.job.name}"
    # finished trials (COMPLETE, PRUNED, FAIL) plus running ones of all processes on the study
    n_trials: int = 20
    n_jobs: int = 1  # trials per batch handed to the launcher at once
    params: dict[str, str] | None = None
    trial_subdir: bool = True  # run directory <sweep dir>/<trial number> (stable across resumes)
    plots: bool = True  # PNG plots of the study in <sweep dir>/plots
    tensorboard: bool = True  # HParams of every finished trial in <sweep dir>/tb
    # seconds between heartbeats of running trials; a trial silent for 2x this long (its sweep
    # process died) is failed by the next sweep process and does not count towards n_trials
    heartbeat_interval: int | None = 60


_store = ConfigStore.instance()
_store.store(group="hydra/sweeper", name="optuna", node=OptunaSweeperConf, provider="sc2hrl")
for _name, _node in [("tpe", TPESamplerConfig), ("random", RandomSamplerConfig), ("cmaes", CmaEsSamplerConfig)]:
    _store.store(group="hydra/sweeper/sampler", name=_name, node=_node, provider="sc2hrl")
for _name, _node in [
    ("none", NopPrunerConfig),
    ("median", MedianPrunerConfig),
    ("successive_halving", SuccessiveHalvingPrunerConfig),
    ("hyperband", HyperbandPrunerConfig),
]:
    _store.store(group="hydra/sweeper/pruner", name=_name, node=_node, provider="sc2hrl")
