"""The sweep loop: open the study, ask a batch, launch it through Hydra's launcher, tell."""

from __future__ import annotations

import logging
import math
import os
import socket
import uuid
import zlib
from pathlib import Path
from typing import Any

import optuna
from hydra.core.plugins import Plugins
from hydra.core.utils import JobReturn, JobStatus
from hydra.plugins.sweeper import Sweeper
from hydra.types import HydraContext, TaskFunction
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf
from optuna.trial import TrialState

from sc2hrl.sweeps import trial as trial_api

from . import budget, reports, search_space
from .config import Direction

log = logging.getLogger(__name__)


class SweepError(ValueError):
    """A sweep that cannot start as asked (the plugin class prints it as one line, exit 2)."""

DISCARDED_MARK = ".discarded"  # in a discarded trial's run directory
SIGNATURE_ATTR = "sc2hrl_sweep"  # the creating sweep's search space and fixed overrides (a join must match)


def storage_url(storage: str | None, sweep_dir: str) -> str:
    """The storage URL the jobs get: default SQLite file in the sweep dir, paths made absolute."""
    if storage is None:
        return f"sqlite:///{Path(sweep_dir).absolute() / 'optuna.db'}"
    if storage in ("inmemory", trial_api.INMEMORY_PREFIX):
        return f"{trial_api.INMEMORY_PREFIX}{uuid.uuid4().hex}"
    for prefix in ("sqlite:///", trial_api.JOURNAL_PREFIX):
        if storage.startswith(prefix) and not storage.startswith(prefix + ":memory:"):
            path = storage[len(prefix):]
            path = path[2:] if prefix == trial_api.JOURNAL_PREFIX and path.startswith("//") else path
            return prefix + str(Path(path).absolute())
    return storage


class OptunaSweeperImpl(Sweeper):
    """See ``OptunaSweeperConf`` (config.py) for the settings and docs/sweeps.md for their use."""

    def __init__(
        self,
        sampler: DictConfig,
        pruner: DictConfig,
        direction: Any,
        storage: str | None,
        study_name: str,
        n_trials: int,
        n_jobs: int,
        params: DictConfig | None,
        trial_subdir: bool,
        plots: bool,
        tensorboard: bool,
        heartbeat_interval: int | None,
    ) -> None:
        self.sampler_cfg = sampler
        self.pruner_spec = OmegaConf.to_container(pruner, resolve=True) if pruner else None
        self.direction = direction.name if isinstance(direction, Direction) else str(direction)
        self.storage, self.study_name = storage, study_name
        self.n_trials, self.n_jobs, self.n_jobs_asked = n_trials, max(1, n_jobs), n_jobs
        self.params = params
        self.trial_subdir, self.plots, self.tensorboard = trial_subdir, plots, tensorboard
        self.heartbeat_interval = heartbeat_interval
        self.job_idx = 0

    def setup(self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig) -> None:
        """Keep the config and build the launcher that runs the trials."""
        self.config, self.hydra_context = config, hydra_context
        self.launcher = Plugins.instance().instantiate_launcher(
            config=config, hydra_context=hydra_context, task_function=task_function
        )
        self.sweep_dir = str(config.hydra.sweep.dir)

    def _validate_fixed(self, fixed: list[str]) -> None:
        """Compose the trials' config with the fixed settings alone and run the task's own checks once,
        so that settings no trial could run with stop the sweep before its first trial."""
        try:
            from sc2hrl.config.errors import ConfigError
            from sc2hrl.config.validate import validate_train
        except ImportError:  # the plugin serves another task
            return
        try:
            cfg = self.hydra_context.config_loader.load_sweep_config(self.config, list(fixed))
        except Exception as e:  # noqa: BLE001 - Hydra's composition errors, one line
            raise SweepError(f"the sweep's fixed settings do not compose: {e}") from e
        if "train" not in cfg or "agent" not in cfg:  # not train.py's config
            return
        try:
            validate_train(cfg)
        except ConfigError as e:
            raise SweepError(f"no trial can run with the sweep's fixed settings: {e}") from e

    @staticmethod
    def _check_signature(study: optuna.Study, signature: dict) -> None:
        """A joining sweep must search the same space with the same fixed settings as the study's
        creator: otherwise its trials would be mixed with incompatible ones (another agent, space or
        budget) and the best trial taken across them. Studies written before signatures get this one."""
        old = study.user_attrs.get(SIGNATURE_ATTR)
        if old is None:
            study.set_user_attr(SIGNATURE_ATTR, signature)
            return
        if old == signature:
            return
        diffs = []
        for name in sorted(set(old["space"]) | set(signature["space"])):
            a, b = old["space"].get(name), signature["space"].get(name)
            if a != b:
                diffs.append(f"{name}: {a or 'not searched'} in the study, {b or 'not searched'} now")
        gone = sorted(set(old["fixed"]) - set(signature["fixed"]))
        new = sorted(set(signature["fixed"]) - set(old["fixed"]))
        if gone:
            diffs.append(f"fixed in the study, not now: {' '.join(gone)}")
        if new:
            diffs.append(f"fixed now, not in the study: {' '.join(new)}")
        raise SweepError(f"study {study.study_name!r} was created by another sweep ({'; '.join(diffs)}): "
                         "its trials would be mixed with this one's; choose another hydra.sweeper.study_name "
                         "or hydra.sweep.dir")

    def _open_study(self, url: str, signature: dict | None = None) -> optuna.Study:
        storage = trial_api.open_storage(url, heartbeat_interval=self.heartbeat_interval)
        pruner = trial_api.build_pruner(self.pruner_spec)
        seed = self.sampler_cfg.get("seed")
        try:
            study = optuna.create_study(
                storage=storage, study_name=self.study_name, direction=self.direction,
                sampler=instantiate(self.sampler_cfg), pruner=pruner,
            )
            log.info("Created study %r in %s", self.study_name, url)
        except optuna.exceptions.DuplicatedStudyError as exists:
            # a joining process (resume or another worker) must not repeat the creator's draws
            if seed is not None:
                seed = (seed + zlib.crc32(f"{socket.gethostname()}:{os.getpid()}".encode())) % 2**31
            sampler = instantiate(self.sampler_cfg, **({} if seed is None else {"seed": seed}))
            study = optuna.load_study(study_name=self.study_name, storage=storage, sampler=sampler, pruner=pruner)
            if study.direction.name.lower() != self.direction:
                raise SweepError(f"study {self.study_name!r} exists with direction {study.direction.name}") from exists
            if signature is not None:
                self._check_signature(study, signature)
            log.info("Joined study %r in %s (%d trials so far)", self.study_name, url, len(study.trials))
        else:
            if signature is not None:
                study.set_user_attr(SIGNATURE_ATTR, signature)
        study.set_user_attr(trial_api.PRUNER_ATTR, self.pruner_spec)
        return study

    def _overrides(self, trial: optuna.trial.Trial, space: dict, fixed: list[str], url: str) -> list[str]:
        env = "++hydra.job.env_set."
        out = [f"{name}={search_space.format_value(trial._suggest(name.lstrip('+'), dist))}"
               for name, dist in space.items()]
        out += fixed
        out += [
            f"{env}{trial_api.ENV_STORAGE}={search_space.quote(url)}",
            f"{env}{trial_api.ENV_STUDY}={search_space.quote(self.study_name)}",
            f"{env}{trial_api.ENV_TRIAL}={trial.number}",
        ]
        if self.trial_subdir:
            out.append(f"hydra.sweep.subdir={trial.number}")
        return out

    def _mark_discarded(self, number: int, reason: str) -> None:
        """A discarded trial's directory says so (``.discarded``): the aggregation of a sweep's runs
        (``python -m sc2hrl.sweeps.aggregate``) leaves it out; the trial is redone under a new number."""
        run = Path(self.sweep_dir) / str(number)
        if self.trial_subdir and run.is_dir():
            (run / DISCARDED_MARK).write_text(reason + "\n")

    def _tell(self, study: optuna.Study, trial: optuna.trial.Trial, ret: JobReturn, writer: Any) -> None:
        error: BaseException | None = None
        if ret.status == JobStatus.FAILED:
            error = ret._return_value  # JobReturn.return_value would re-raise it
        if isinstance(error, optuna.TrialPruned):
            study.tell(trial, state=TrialState.PRUNED)
            log.info("Trial %d pruned", trial.number)
        elif error is not None:
            self._fail(study, trial, f"{type(error).__name__}: {error}", error)
        else:
            try:
                value = float(ret.return_value)
            except (TypeError, ValueError):
                value = math.nan
            if not math.isfinite(value):
                self._fail(study, trial, f"objective returned {ret.return_value!r}, not a finite float")
            else:
                study.tell(trial, value)
                log.info("Trial %d finished: %s with %s", trial.number, value, trial.params)
        reports.hparams(writer, study, trial.number)

    @staticmethod
    def _fail(study: optuna.Study, trial: optuna.trial.Trial, reason: str, error: BaseException | None = None) -> None:
        exc_info = (type(error), error, error.__traceback__) if error is not None else None
        log.warning("Trial %d failed: %s", trial.number, reason, exc_info=exc_info)
        trial.set_user_attr(budget.FAIL_REASON, reason)
        study.tell(trial, state=TrialState.FAIL)

    def sweep(self, arguments: list[str]) -> None:
        """Run batches of ``n_jobs`` trials until the study has spent ``n_trials``."""
        budget.quiet_heartbeat_warnings()
        if self.n_trials < 1:
            raise SweepError(f"hydra.sweeper.n_trials must be >= 1, got {self.n_trials}")
        if self.n_jobs_asked < 1:
            raise SweepError(f"hydra.sweeper.n_jobs must be >= 1, got {self.n_jobs_asked}")
        params = [f"{k}={v}" for k, v in (self.params or {}).items()]
        try:
            space, fixed = search_space.parse(params + list(arguments))
        except ValueError as e:  # Optuna's check of a distribution (log scale with low <= 0, low > high)
            raise SweepError(str(e)) from e
        self._validate_fixed(fixed)
        Path(self.sweep_dir).mkdir(parents=True, exist_ok=True)
        url = storage_url(self.storage, self.sweep_dir)
        if url.startswith(trial_api.INMEMORY_PREFIX):
            trial_api.register_storage(url, optuna.storages.InMemoryStorage())
        signature = {"space": {name: search_space.describe(dist) for name, dist in sorted(space.items())},
                     "fixed": sorted(fixed)}
        study = self._open_study(url, signature)
        log.info("Search space: %s; fixed: %s", space, fixed)
        heartbeat = budget.Heartbeat(study._storage, self.heartbeat_interval)
        writer = reports.hparams_writer(self.sweep_dir) if self.tensorboard else None
        try:
            while trials := budget.ask(study, self.n_trials, self.n_jobs):
                heartbeat.beat_for(trials)
                try:
                    overrides = [self._overrides(t, space, fixed, url) for t in trials]
                    returns = self.launcher.launch(overrides, initial_job_idx=self.job_idx)
                except BaseException as e:  # Ctrl-C, a launcher or config error: redo these later
                    for t in trials:
                        budget.discard(study, t, f"interrupted: {type(e).__name__}")
                        self._mark_discarded(t.number, f"interrupted: {type(e).__name__}")
                    raise
                self.job_idx += len(returns)
                for t, ret in zip(trials, returns):
                    self._tell(study, t, ret, writer)
        except KeyboardInterrupt:
            log.warning("Interrupted: finished trials are kept, the interrupted ones redone on rerun")
            raise SystemExit(130) from None
        finally:
            heartbeat.stop()
            if writer is not None:
                writer.close()
            reports.write(study, self.sweep_dir, url, plots=self.plots)
