"""Checkpoints: one state dict per file, written to a temporary file and renamed."""

from __future__ import annotations

import errno
import os
import random
import re
from pathlib import Path

import numpy as np
import torch

LATEST = "latest.pt"
BEST = "best.pt"
STUDENT = "student.pt"  # a distill.py run's multi-head network


class CheckpointError(ValueError):
    """A checkpoint that cannot be written (disk full, ...) or read (truncated, empty, foreign)."""


_PERIODIC = re.compile(r"^ep_(\d+)\.pt$")
NAMES = {"latest": LATEST, "best": BEST, "student": STUDENT}


def resolve(run_dir: Path, which: str = "latest", best_falls_back: bool = False) -> Path:
    """The one checkpoint resolver: ``latest``, ``best``, ``student`` (a distill.py run) or a file
    name in ``<run>/checkpoints``. ``best_falls_back``: ``best`` means ``latest`` where the run
    has no best.pt (it has one only when training ran periodic evaluations)."""
    directory = Path(run_dir) / "checkpoints"
    names = [NAMES.get(which, which)]
    if which == "best" and best_falls_back:
        names.append(LATEST)
    for name in names:
        if (directory / name).is_file():
            return directory / name
    if which == "student":
        raise FileNotFoundError(f"{run_dir} is not a distill.py run (no checkpoints/{STUDENT})")
    hint = " (best.pt exists only when training ran periodic evaluations)" if which == "best" else ""
    raise FileNotFoundError(f"checkpoint={which}: no {names[0]} in {directory}{hint}")


def select(run_dir: Path, which: str) -> list[Path]:
    """:func:`resolve`, or for ``all`` every periodic checkpoint and latest.pt, in training order."""
    if which == "latest" and not (Path(run_dir) / "checkpoints" / LATEST).is_file() \
            and (Path(run_dir) / "checkpoints" / BEST).is_file():
        return [Path(run_dir) / "checkpoints" / BEST]  # a run kept for acting (zoo/) holds best.pt alone
    if which != "all":
        return [resolve(run_dir, which)]
    directory = Path(run_dir) / "checkpoints"
    paths = [p for _, p in periodic(directory)]
    if (directory / LATEST).is_file():
        paths.append(directory / LATEST)
    if not paths:
        raise FileNotFoundError(f"checkpoint=all: no checkpoint in {directory}")
    return paths


def save_atomic(state: dict, path: Path) -> None:
    """``torch.save`` to ``path.tmp`` then rename: a crash never leaves a half-written file. A failed
    write (a full disk, say) removes the temporary file and raises one :class:`CheckpointError`;
    the previous file at ``path`` stays as it was."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    try:
        torch.save(state, tmp)
        os.replace(tmp, path)
    except (OSError, RuntimeError) as e:  # torch wraps a failed write of its zip file in RuntimeError
        tmp.unlink(missing_ok=True)
        cause = e if isinstance(e, OSError) else (e.__cause__ or e.__context__ or e)
        full = isinstance(cause, OSError) and cause.errno in (errno.ENOSPC, errno.EDQUOT)
        why = "the disk is full" if full else f"{type(cause).__name__}: {str(cause).splitlines()[0] if str(cause) else ''}"
        raise CheckpointError(f"cannot write checkpoint {path}: {why}; {path.name} keeps its previous content") from e


def load(path: Path, map_location: str | torch.device = "cpu") -> dict:
    """Load a checkpoint with a one-line error when it is missing or unreadable."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint at {path}")
    if path.stat().st_size == 0:
        raise CheckpointError(f"cannot read checkpoint {path}: the file is empty")
    try:
        state = torch.load(path, map_location=map_location, weights_only=False)
    except Exception as e:  # torch raises several types for corrupt files
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise CheckpointError(f"cannot read checkpoint {path} (truncated or not a checkpoint): {first}") from e
    if not isinstance(state, dict):
        raise CheckpointError(f"cannot read checkpoint {path}: it holds a {type(state).__name__}, not a state dict")
    return state


def restore_into(target, state: dict, path: Path | str = "the checkpoint") -> None:
    """``target.set_state(state)`` with one :class:`CheckpointError` line naming what does not fit
    (a size mismatch of the network, missing or unexpected keys) when the checkpoint is not of
    this config."""
    try:
        target.set_state(state)
    except (KeyError, RuntimeError, ValueError) as e:
        lines = [ln.strip() for ln in str(e).strip().splitlines() if ln.strip()] or [type(e).__name__]
        detail = next((ln for ln in lines if ln.startswith(("size mismatch", "Missing key", "Unexpected key"))),
                      lines[0])
        raise CheckpointError(f"{path} does not fit this run's config: {detail}") from e


def periodic(directory: Path) -> list[tuple[int, Path]]:
    """``(episode, path)`` of the periodic checkpoints ``ep_000050.pt`` ..., in episode order."""
    if not directory.is_dir():
        return []
    found = [(int(m.group(1)), p) for p in directory.iterdir() if (m := _PERIODIC.match(p.name))]
    return sorted(found)


def prune(directory: Path, keep: int) -> None:
    """Delete all but the newest ``keep`` periodic checkpoints (keep = 0 keeps all)."""
    if keep > 0:
        for _, path in periodic(directory)[:-keep]:
            path.unlink(missing_ok=True)


def rng_state() -> dict:
    """Global generator states of python, numpy and torch."""
    return {"python": random.getstate(), "numpy": np.random.get_state(), "torch": torch.get_rng_state()}


def set_rng_state(state: dict) -> None:
    random.setstate(state["python"])
    np.random.set_state(state["numpy"])
    torch.set_rng_state(state["torch"])
