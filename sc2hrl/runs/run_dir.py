"""Run directories: locked while a process trains (or distils) into them; removed again when a
command failed before writing anything of its own.

The lock is ``fcntl.flock`` on ``<run>/.lock``: the kernel releases it when the process ends in any way
(``kill -9`` included), so a stale lock never blocks a resume. POSIX only; where ``fcntl`` is
missing (Windows) the lock is a no-op.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None

LOCK = ".lock"
HYDRA_FILES = {"config.yaml", "hydra.yaml", "overrides.yaml"}


class RunInUse(RuntimeError):
    """Another process holds the run directory."""


class RunLock:
    """Context manager (or :meth:`acquire` for the process lifetime) holding ``<run>/.lock``."""

    def __init__(self, run_dir: Path):
        self.path = Path(run_dir) / LOCK
        self._fd: int | None = None

    def acquire(self) -> RunLock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                owner = os.read(fd, 32).decode(errors="replace").strip() or "?"
                os.close(fd)
                raise RunInUse(f"{self.path.parent} is in use by another process (pid {owner}); wait for it "
                               "to finish or choose another directory") from None
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode())
        self._fd = fd
        return self

    def release(self) -> None:
        if self._fd is not None:
            os.close(self._fd)  # closing the descriptor releases the flock
            self._fd = None

    def __enter__(self) -> RunLock:
        return self.acquire()

    def __exit__(self, *exc) -> None:
        self.release()


def discard_if_untouched(run_dir: Path, stop_at: Path | None = None) -> bool:
    """Remove ``run_dir`` if it holds nothing but what Hydra wrote at the job's start (``.hydra/``
    with its three files, ``<job>.log`` files, an empty lock file), then its parents that became
    empty, up to ``stop_at`` (default: the working directory). A failed command leaves no run
    directory behind. Returns whether it removed ``run_dir``."""
    run_dir = Path(run_dir).resolve()
    if not run_dir.is_dir():
        return False
    for entry in run_dir.iterdir():
        if entry.name == ".hydra" and entry.is_dir() and {e.name for e in entry.iterdir()} <= HYDRA_FILES:
            continue
        if entry.suffix == ".log" or entry.name == LOCK:
            continue
        return False
    shutil.rmtree(run_dir)
    stop = Path(stop_at or Path.cwd()).resolve()
    parent = run_dir.parent
    while parent != stop and stop in parent.parents and not any(parent.iterdir()):
        parent.rmdir()
        parent = parent.parent
    return True
