"""How many trials a study has spent, asking for new ones without overshooting, heartbeats.

Several sweep processes may work on one study (one storage + study name), on any machines. Each
counts the trials that are *spent*: COMPLETE, PRUNED, FAIL with a ``fail_reason`` (the job ran and
failed), and RUNNING/WAITING ones of any process. Trials that were interrupted (Ctrl-C, a launcher
error, a sweep process that died and stopped its heartbeat) are FAIL without ``fail_reason``: they
are not spent, so a later run redoes them.

Two processes can count at the same moment and both ask. Trial numbers are handed out atomically
by the storage, so after asking, a process counts the spent trials numbered *below* its new one;
when those already fill ``n_trials`` the new trial is surplus: it is failed at once with
``discarded`` set and not spent. Together the processes finish exactly ``n_trials``.
"""

from __future__ import annotations

import logging
import threading
import warnings

import optuna
from optuna.trial import TrialState

log = logging.getLogger(__name__)
FAIL_REASON = "fail_reason"
DISCARDED = "discarded"


def quiet_heartbeat_warnings() -> None:
    """Silence Optuna's warnings that heartbeats are experimental and meant for Study.optimize.

    Called when a sweep starts, not at import: Hydra imports plugins inside ``catch_warnings``,
    which would discard filters set at import time.
    """
    for message in (r".*heartbeat_interval", r".*fail_stale_trials"):
        warnings.filterwarnings("ignore", message=message, category=optuna.exceptions.ExperimentalWarning)
    warnings.filterwarnings("ignore", message="Heartbeat of storage is supposed to be used with Study.optimize")


def is_spent(trial: optuna.trial.FrozenTrial) -> bool:
    """Whether ``trial`` counts towards ``n_trials``."""
    if trial.state == TrialState.FAIL:
        return FAIL_REASON in trial.user_attrs
    return True  # COMPLETE, PRUNED, RUNNING, WAITING


def n_spent(study: optuna.Study, below: int | None = None) -> int:
    """Spent trials of ``study`` (only those numbered below ``below`` when given)."""
    trials = study.get_trials(deepcopy=False)
    return sum(is_spent(t) for t in trials if below is None or t.number < below)


def discard(study: optuna.Study, trial: optuna.trial.Trial, reason: str) -> None:
    """End ``trial`` as FAIL that does not count towards ``n_trials`` (redone later)."""
    try:
        trial.set_user_attr(DISCARDED, reason)
        study.tell(trial, state=TrialState.FAIL)
    except (optuna.exceptions.UpdateFinishedTrialError, RuntimeError, ValueError) as e:
        log.debug("trial %d already finished: %s", trial.number, e)


def ask(study: optuna.Study, n_trials: int, batch: int) -> list[optuna.trial.Trial]:
    """Up to ``batch`` new trials, never more than ``n_trials`` spent over all processes."""
    optuna.storages.fail_stale_trials(study)
    trials: list[optuna.trial.Trial] = []
    for _ in range(min(batch, n_trials - n_spent(study))):
        trial = study.ask()
        if n_spent(study, below=trial.number) >= n_trials:
            discard(study, trial, "surplus: other sweep processes already spent n_trials")
            break
        trials.append(trial)
    return trials


class Heartbeat:
    """Record a heartbeat of the running trials every ``interval`` seconds (RDB storages only).

    While the sweep process lives, its trials stay alive; once it dies, the next process that asks
    for trials fails them as stale (``optuna.storages.fail_stale_trials``) and redoes them.
    """

    def __init__(self, storage: object, interval: int | None) -> None:
        self._storage = storage
        self._interval = interval
        self._trial_ids: list[int] = []
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    @property
    def enabled(self) -> bool:
        """Whether the storage supports heartbeats and an interval is set."""
        return self._interval is not None and hasattr(self._storage, "record_heartbeat")

    def beat_for(self, trials: list[optuna.trial.Trial]) -> None:
        """Keep these trials alive from now on (replacing the previous batch)."""
        if not self.enabled:
            return
        self._trial_ids = [t._trial_id for t in trials]
        self._beat()
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, name="optuna-heartbeat", daemon=True)
            self._thread.start()

    def _beat(self) -> None:
        for trial_id in list(self._trial_ids):
            try:
                self._storage.record_heartbeat(trial_id)  # type: ignore[attr-defined]
            except Exception as e:  # a database hiccup must not kill the sweep
                log.warning("heartbeat of trial id %d failed: %s", trial_id, e)

    def _run(self) -> None:
        while not self._stop.wait(self._interval):
            self._beat()

    def stop(self) -> None:
        """Stop the heartbeat thread."""
        self._stop.set()
