"""What the benchmark scripts share: run an entry point of the project, read a run's CSV, play a scripted
policy on façade episodes.

The scripts run as ``python benchmarks/<name>.py``, so this folder is on ``sys.path`` and they
import it as ``_entry``.
"""

from __future__ import annotations

import csv
import subprocess
import sys
import time
from pathlib import Path

from tqdm import tqdm

ROOT = Path(__file__).resolve().parents[1]


def run_entry(script: str, *overrides: str) -> float:
    """``python <script> <overrides>`` from the repo root (fails on a non-zero exit); wall seconds."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, str(ROOT / script), *overrides], cwd=ROOT, check=True)
    return time.perf_counter() - t0


def read_rows(path: Path) -> list[dict]:
    """The rows of a results CSV as dicts."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def facade_scores(env, policy, episodes: int, seed: int = 20000, desc: str | None = None) -> list[float]:
    """The game score of ``episodes`` episodes of ``policy(obs, info) -> action`` on the gymnasium
    env ``env`` (seeds ``seed``, ``seed + 1``, ...), closing the env after them."""
    totals = []
    for e in tqdm(range(episodes), desc=desc, leave=False, disable=desc is None):
        obs, info = env.reset(seed=seed + e)
        total, done = 0.0, False
        while not done:
            obs, _, terminated, truncated, info = env.step(policy(obs, info))
            total += info["score"]
            done = terminated or truncated
        totals.append(total)
    env.close()
    return totals


def write_table(path: Path, title: str, intro: str, header: list[str], rows: list[str]) -> None:
    """A results file: ``# title``, the intro paragraph, a markdown table of ``header`` and ``rows``."""
    lines = [f"# {title}", "", intro, "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header), *rows, ""]
    path.write_text("\n".join(lines))
    print(f"wrote {path}")
