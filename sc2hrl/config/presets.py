"""The presets of ``conf/experiment/``, each with the first line of its comment: what it gives.

    python -m sc2hrl.config.presets              # the recommended presets
    python -m sc2hrl.config.presets --all        # also report/ (the 2019 report's runs) and ablations/

``python train.py experiment=<name>`` runs one; the files say what they set and why.
"""

from __future__ import annotations

import argparse
from pathlib import Path

EXPERIMENTS = Path(__file__).resolve().parents[2] / "conf" / "experiment"
GROUPS = {"": "recommended", "report": "the 2019 report's own runs", "ablations": "ablations and history"}


def summary(path: Path) -> str:
    """The first comment line after ``# @package``: what the preset gives."""
    for line in path.read_text().splitlines():
        if line.startswith("#") and "@package" not in line:
            return line.lstrip("# ").strip()
    return ""


def presets(group: str = "") -> list[tuple[str, str]]:
    """(name for ``experiment=``, summary) of the presets directly in ``group`` ('' is the top level)."""
    folder = EXPERIMENTS / group
    return [((f"{group}/" if group else "") + p.stem, summary(p)) for p in sorted(folder.glob("*.yaml"))]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--all", action="store_true", help="also the report's runs and the ablations")
    args = parser.parse_args(argv)
    for group, title in GROUPS.items():
        if group and not args.all:
            continue
        rows = presets(group)
        width = max(len(n) for n, _ in rows)
        print(f"{title} (python train.py experiment=<name>):")
        for name, text in rows:
            print(f"  {name:<{width}}  {text}")
        print()
    if not args.all:
        print("python -m sc2hrl.config.presets --all: also report/ (the 2019 report's runs) and ablations/")


if __name__ == "__main__":
    main()
