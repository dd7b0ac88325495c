"""The README and the guides stay true: the generated table is fresh, every train.py command composes,
every relative link points at a file."""

import re
import shlex
import subprocess
import sys

import pytest
from hydra import compose, initialize_config_dir

from sc2hrl.config.store import register_configs
from tests.conftest import ROOT

DOCS = [ROOT / "README.md", ROOT / "benchmarks" / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def code_lines(path):
    text = path.read_text()
    for block in re.findall(r"```bash\n(.*?)```", text, flags=re.S):
        for line in block.replace("\\\n", " ").splitlines():  # continuation lines joined
            line = line.split("  #")[0].strip()
            if line.startswith("python train.py") and "--help" not in line:
                yield line


TRAIN_COMMANDS = sorted({(p.name, c) for p in DOCS for c in code_lines(p)})


def test_the_what_works_table_is_the_generated_one():
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "what_works.py"), "--check"], cwd=ROOT,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_a_row_of_four_seeds_or_more_gives_the_iqm_with_its_interval():
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import what_works

    assert what_works._score([1.0, 2.0, 3.0]) == "2.00 (worst 1.00)"
    # the IQM of 1, 2, 3, 10 is the mean of 2 and 3: the outlier moves the mean, not the IQM
    four = what_works._score([1.0, 2.0, 3.0, 10.0])
    assert four.startswith("4.00 (worst 1.00); IQM 2.50 [") and four.endswith("]")


@pytest.mark.parametrize("doc,command", TRAIN_COMMANDS)
def test_every_documented_train_command_composes(doc, command):
    args = shlex.split(re.sub(r"<[^>]*>", "PLACEHOLDER", command))[2:]
    # placeholders (<run dir>), the sweep flag, resumes and Hydra's own settings are not the run's config
    args = [a for a in args if a != "-m" and "PLACEHOLDER" not in a and not a.startswith(("resume=", "hydra.", "hydra/"))]
    args = [a for a in args if not re.search(r"=(tag|interval|choice|range)\(", a)]  # the sweeper's search space
    if any("," in a and "=" in a and "[" not in a for a in args):  # a multirun list: compose its first value
        args = [a.split(",")[0] if "," in a and "[" not in a else a for a in args]
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("train", overrides=args)
    assert cfg.agent is not None


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_every_relative_link_points_at_a_file(path):
    missing = []
    for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", path.read_text()):
        if target.startswith(("http://", "https://", "mailto:")):
            continue
        if not (path.parent / target).exists():
            missing.append(target)
    assert not missing, missing
