"""Results of a run: CSV lists and PNG plots under ``<run>/results``."""

from __future__ import annotations

import csv
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

EPISODE_FIELDS = ("episode", "step", "return", "length", "epsilon", "loss", "mean_q", "wall_time", "score")
TRAIN_EVAL_FIELDS = ("episode", "step", "mean_return", "std_return", "mean_score")


class CsvLog:
    """Append rows to a CSV file, writing the header once (so resumed runs extend it)."""

    def __init__(self, path: Path, fields: Sequence[str]):
        self.path, self.fields = Path(path), tuple(fields)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        new = not self.path.exists() or self.path.stat().st_size == 0
        self._file = open(self.path, "a", newline="")
        self._writer = csv.DictWriter(self._file, fieldnames=self.fields)
        if new:
            self._writer.writeheader()

    def write(self, **row) -> None:
        self._writer.writerow(row)
        self._file.flush()

    def close(self) -> None:
        self._file.close()


def cut_rows(path: Path, key: str, last: int) -> int:
    """Keep only the rows of a CSV log whose ``key`` is at most ``last`` (a resumed run cuts its
    logs back to its checkpoint); rewritten atomically. Returns the number of rows dropped."""
    path = Path(path)
    if not path.is_file():
        return 0
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        fields, rows = reader.fieldnames, list(reader)
    if not fields:
        return 0
    keep = [r for r in rows if r.get(key) not in (None, "") and float(r[key]) <= last]
    if len(keep) == len(rows):
        return 0
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(keep)
    os.replace(tmp, path)
    return len(rows) - len(keep)


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """A CSV file as a dict of float columns (empty columns for an empty file)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: np.array([float(r[k]) if r[k] not in ("", None) else np.nan for r in rows]) for k in rows[0]}


def pyplot():
    """matplotlib's pyplot on the Agg backend (no screen). Imported on the first plot, not at the top:
    matplotlib costs ~0.2 s of every start-up, and the backend must be chosen before pyplot's import."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_training(run_dir: Path, window: int = 20) -> Path | None:
    """Episode returns with a rolling mean, and periodic evaluations: ``results/training.png``."""
    results = Path(run_dir) / "results"
    if not (results / "episodes.csv").exists():
        return None
    ep = read_csv(results / "episodes.csv")
    if not ep:
        return None
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(ep["episode"], ep["return"], lw=0.6, alpha=0.4, label="episode return")
    if len(ep["return"]) >= window:
        kernel = np.ones(window) / window
        ax.plot(ep["episode"][window - 1:], np.convolve(ep["return"], kernel, "valid"), lw=1.5,
                label=f"rolling mean ({window})")
    if (results / "train_evaluations.csv").exists() and (ev := read_csv(results / "train_evaluations.csv")):
        ax.errorbar(ev["episode"], ev["mean_return"], yerr=ev["std_return"], fmt="o-", ms=3, capsize=2,
                    label="greedy evaluation")
    ax.set_xlabel("episode")
    ax.set_ylabel("return")
    ax.legend(loc="best")
    ax.grid(alpha=0.3)
    out = results / "training.png"
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_progression(episodes: Sequence[int], means: Sequence[float], stds: Sequence[float], path: Path,
                     title: str = "") -> Path:
    """Mean and std of test returns per saved checkpoint (the report's performance progression)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    m, s = np.asarray(means, float), np.asarray(stds, float)
    ax.plot(episodes, m, "o-", ms=3)
    ax.fill_between(episodes, m - s, m + s, alpha=0.25)
    ax.set_xlabel("training episode of checkpoint")
    ax.set_ylabel("test return (mean +- std)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_histogram(returns: Sequence[float], path: Path, title: str = "") -> Path:
    """Histogram of test returns."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.hist(np.asarray(returns, float), bins=min(50, max(5, len(returns) // 10)))
    ax.set_xlabel("test return")
    ax.set_ylabel("episodes")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
