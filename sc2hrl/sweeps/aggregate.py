"""Mean +- std learning curves over the seeds of a multirun.

    python -m sc2hrl.sweeps.aggregate multirun/2026-12-13/17-40-00 [--eval] [--window 10]

Reads every job's ``results/episodes.csv`` (or, with ``--eval``, ``results/train_evaluations.csv``)
under the directory, groups jobs by their overrides without ``seed`` (so ``seed=0,1,2
optim.lr=1e-4,1e-3`` gives two curves of three seeds each), smooths each run with a moving average
of ``--window`` episodes, keeps the episodes every run of a group reached, and writes
``<dir>/aggregate/learning_curve.csv`` (group, episode, mean, std, n) and ``learning_curve.png``.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pandas as pd
import yaml

from sc2hrl.runs.results import pyplot

DISCARDED_MARK = ".discarded"  # written by the Optuna sweeper (hydra_plugins/sc2hrl_optuna_sweeper/_impl.py)
SEED_KEY = re.compile(r"^\+{0,2}seed=")


def find_runs(root: Path, eval_curve: bool = False) -> list[Path]:
    """Run directories under ``root`` that have the results file to aggregate."""
    name = "train_evaluations.csv" if eval_curve else "episodes.csv"
    # a trial the sweeper discarded (interrupted, redone under another number) is not a run of the sweep
    return sorted(p.parent.parent for p in Path(root).rglob(f"results/{name}")
                  if not (p.parent.parent / DISCARDED_MARK).exists())


def group_of(run: Path) -> str:
    """A run's overrides without its seed, e.g. ``optim.lr=0.001`` ('' when only seeds differ)."""
    path = run / ".hydra" / "overrides.yaml"
    overrides = yaml.safe_load(path.read_text()) if path.exists() else []
    return " ".join(o for o in overrides or [] if not SEED_KEY.match(o))


def load_curve(run: Path, eval_curve: bool, window: int) -> pd.Series:
    """One run's (smoothed) return per episode."""
    if eval_curve:
        df, column = pd.read_csv(run / "results" / "train_evaluations.csv"), "mean_return"
    else:
        df, column = pd.read_csv(run / "results" / "episodes.csv"), "return"
    curve = df.drop_duplicates("episode", keep="last").set_index("episode")[column].astype(float)
    return curve if eval_curve or window <= 1 else curve.rolling(window, min_periods=1).mean()


def aggregate(runs: list[Path], eval_curve: bool = False, window: int = 10) -> pd.DataFrame:
    """Columns group, episode, mean, std, n over the runs of each group (episodes all reached)."""
    groups: dict[str, list[pd.Series]] = {}
    for run in runs:
        groups.setdefault(group_of(run), []).append(load_curve(run, eval_curve, window))
    frames = []
    for group, curves in groups.items():
        table = pd.concat(curves, axis=1, join="inner")  # the episodes every seed reached
        frames.append(pd.DataFrame({
            "group": group or "all", "episode": table.index, "mean": table.mean(axis=1).values,
            "std": table.std(axis=1, ddof=0).values, "n": table.shape[1],
        }))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=["group", "episode", "mean", "std", "n"])


def plot(curves: pd.DataFrame, path: Path, ylabel: str) -> None:
    """One line per group with a mean +- std band."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for group, df in curves.groupby("group", sort=False):
        line, = ax.plot(df["episode"], df["mean"], label=f"{group} (n={df['n'].iloc[0]})")
        ax.fill_between(df["episode"], df["mean"] - df["std"], df["mean"] + df["std"],
                        color=line.get_color(), alpha=0.2)
    ax.set_xlabel("episode")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Command line entry point; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("root", type=Path, help="a multirun (sweep) directory")
    parser.add_argument("--eval", action="store_true", help="aggregate periodic evaluations instead")
    parser.add_argument("--window", type=int, default=10, help="moving average over episodes (1: off)")
    parser.add_argument("--out", type=Path, help="output folder (default <root>/aggregate)")
    args = parser.parse_args(argv)
    runs = find_runs(args.root, args.eval)
    if not runs:
        parser.error(f"no results/{'train_evaluations' if args.eval else 'episodes'}.csv under {args.root}")
    curves = aggregate(runs, args.eval, args.window)
    out = args.out or args.root / "aggregate"
    out.mkdir(parents=True, exist_ok=True)
    curves.to_csv(out / "learning_curve.csv", index=False)
    plot(curves, out / "learning_curve.png", "evaluation mean return" if args.eval else "episode return")
    for group, df in curves.groupby("group", sort=False):
        last = df.iloc[-1]
        print(f"{group}: {int(last['n'])} runs, episode {int(last['episode'])}: {last['mean']:.2f} +- {last['std']:.2f}")
    print(f"wrote {out / 'learning_curve.csv'} and {out / 'learning_curve.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
