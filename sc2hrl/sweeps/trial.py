"""The training loop's handle on the Optuna trial it runs as, if any.

The Optuna sweeper (``hydra/sweeper=optuna``) launches every trial as an ordinary Hydra job and
tells it who it is through three environment variables, set with ``hydra.job.env_set`` overrides so
they reach the job whatever the launcher (in-process basic launcher, joblib worker processes,
submitit jobs on another machine):

- ``SC2HRL_OPTUNA_STORAGE``: the storage URL (``sqlite:///...``, ``postgresql://...``,
  ``journal:///path/file.log`` or an ``inmemory:<id>`` key of a storage living in this process);
- ``SC2HRL_OPTUNA_STUDY``: the study name;
- ``SC2HRL_OPTUNA_TRIAL``: the trial number.

The job loads the study and the trial from the storage, with the pruner the sweeper wrote into the
study's user attributes (``sc2hrl:pruner``), so pruning decisions are taken against every trial in
the storage, by whichever process runs the job. Outside a sweep :func:`report` is a no-op.

Usage in the loop::

    from sc2hrl.sweeps import trial
    if trial.report(mean_return, step):  # after each periodic evaluation
        ...  # final checkpoint, results files
        raise optuna.TrialPruned()
    ...
    if stop.requested:  # Ctrl-C/SIGTERM caught politely, final checkpoint written
        trial.stop_requested(stop.signal_name)  # in a sweep: KeyboardInterrupt, the sweep stops
"""

from __future__ import annotations

import os
import random
import threading
import time
import warnings
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # optuna is imported lazily: a plain training run never pays for it
    import optuna  # lazily, as above

ENV_STORAGE = "SC2HRL_OPTUNA_STORAGE"
ENV_STUDY = "SC2HRL_OPTUNA_STUDY"
ENV_TRIAL = "SC2HRL_OPTUNA_TRIAL"
PRUNER_ATTR = "sc2hrl:pruner"
JOURNAL_PREFIX = "journal:"
INMEMORY_PREFIX = "inmemory:"

_lock = threading.Lock()
_storages: dict[str, Any] = {}  # url -> storage object, shared by the sweeper and in-process jobs
_current: tuple[tuple[str, str, int], optuna.trial.Trial] | None = None


def register_storage(url: str, storage: Any) -> None:
    """Make ``storage`` the object that :func:`open_storage` returns for ``url`` in this process."""
    with _lock:
        _storages[url] = storage


def open_storage(url: str, heartbeat_interval: int | None = None) -> Any:
    """Open (once per process) the Optuna storage named by ``url``.

    ``journal:<path>`` is an Optuna journal file (works on a shared file system without a database
    server); ``inmemory:<key>`` is a storage registered in this process by the sweeper; anything
    else is an SQLAlchemy URL for Optuna's RDB storage (SQLite gets a 60 s lock timeout so that
    several processes can write to one file). ``heartbeat_interval`` (seconds, RDB only) lets
    other processes fail the running trials of a process that died.
    """
    import optuna  # lazily, as above

    with _lock:
        if url in _storages:
            return _storages[url]
        if url.startswith(INMEMORY_PREFIX):
            raise RuntimeError(
                f"in-memory Optuna storage {url!r} exists only in the sweep process; "
                "use an RDB or journal storage with process launchers"
            )
        if url.startswith(JOURNAL_PREFIX):
            path = url[len(JOURNAL_PREFIX):]
            path = path[2:] if path.startswith("//") else path  # journal:///abs and journal:rel
            backend = optuna.storages.journal.JournalFileBackend(path)
            storage: Any = optuna.storages.JournalStorage(backend)
        else:
            storage = _rdb_storage(url, heartbeat_interval)
        _storages[url] = storage
        return storage


def _rdb_storage(url: str, heartbeat_interval: int | None, attempts: int = 5) -> Any:
    """Optuna's RDB storage; retried because processes that meet on an empty database race to
    create its tables (PostgreSQL: a UniqueViolation on CREATE TYPE) and only one wins."""
    import optuna  # lazily, as above
    import sqlalchemy.exc  # optuna's RDB storage's, lazily with it

    kwargs = {"connect_args": {"timeout": 60}} if url.startswith("sqlite") else {}
    for attempt in range(attempts):
        try:
            return optuna.storages.RDBStorage(url, engine_kwargs=kwargs, heartbeat_interval=heartbeat_interval)
        except sqlalchemy.exc.DBAPIError:
            if attempt == attempts - 1:
                raise
            time.sleep(0.2 + random.random())


def build_pruner(spec: dict | None) -> optuna.pruners.BasePruner:
    """Build an ``optuna.pruners`` pruner from a ``{"_target_": "optuna.pruners.X", **kwargs}`` dict.

    Only classes of ``optuna.pruners`` are accepted: the spec is read from a shared storage.
    """
    import optuna  # lazily, as above

    if not spec:
        return optuna.pruners.NopPruner()
    spec = dict(spec)
    target = str(spec.pop("_target_"))
    module, _, name = target.rpartition(".")
    if module != "optuna.pruners" or not hasattr(optuna.pruners, name):
        raise ValueError(f"pruner {target!r} is not a class of optuna.pruners")
    return getattr(optuna.pruners, name)(**spec)


def _identity() -> tuple[str, str, int] | None:
    storage, study, number = (os.environ.get(k) for k in (ENV_STORAGE, ENV_STUDY, ENV_TRIAL))
    if not (storage and study and number):
        return None
    return storage, study, int(number)


def current() -> optuna.trial.Trial | None:
    """The Optuna trial this job runs as, loaded from its storage; ``None`` outside a sweep."""
    global _current
    identity = _identity()
    if identity is None:
        return None
    if _current is not None and _current[0] == identity:
        return _current[1]
    import optuna  # lazily, as above

    url, name, number = identity
    storage = open_storage(url)
    study_id = storage.get_study_id_from_name(name)
    pruner = build_pruner(storage.get_study_user_attrs(study_id).get(PRUNER_ATTR))
    study = optuna.load_study(study_name=name, storage=storage, pruner=pruner)
    trial_id = storage.get_trial_id_from_study_id_trial_number(study_id, number)
    handle = optuna.trial.Trial(study, trial_id)
    _current = (identity, handle)
    return handle


def report(value: float, step: int) -> bool:
    """Report an intermediate result (e.g. a periodic evaluation's mean return) at ``step``.

    Returns True when the study's pruner says this trial should stop; the caller then finishes
    cleanly and raises ``optuna.TrialPruned``. Outside a sweep it does nothing and returns False.
    """
    handle = current()
    if handle is None:
        return False
    import optuna  # lazily, as above

    try:
        handle.report(float(value), int(step))
    except optuna.exceptions.UpdateFinishedTrialError:
        # another sweep process failed this trial as stale (ours lost its heartbeat): train on
        warnings.warn(f"Optuna trial {handle.number} was already finished by another process", stacklevel=2)
        return False
    return bool(handle.should_prune())


def active() -> bool:
    """Whether this job runs as a trial of an Optuna sweep (cheap: reads the environment)."""
    return _identity() is not None


def stop_requested(signal_name: str = "SIGINT") -> None:
    """Call when the loop stopped early on Ctrl-C/SIGTERM, after its final checkpoint.

    In a sweep it raises KeyboardInterrupt, so that the sweeper records the trial as interrupted
    (redone on rerun) and stops, instead of taking the partial run's return as the trial's value.
    Outside a sweep it does nothing.
    """
    if active():
        raise KeyboardInterrupt(f"{signal_name} during Optuna trial {os.environ[ENV_TRIAL]}")


def conclude(pruned: bool, stop_signal: str = "", episodes: int = 0, last_eval: float | None = None) -> None:
    """After the training loop returned (final checkpoint and results written): on Ctrl-C/SIGTERM
    stop the sweep (:func:`stop_requested`); when :func:`report` said prune, raise
    ``optuna.TrialPruned`` so the sweeper records the trial as PRUNED."""
    if stop_signal:
        stop_requested(stop_signal)
    if pruned:
        import optuna  # lazily, as above

        raise optuna.TrialPruned(f"pruned at episode {episodes} (eval {last_eval:.3f})")
