"""zoo/: every trained agent loads and plays its documented test episodes again, and the hierarchy's
presets train on the zoo's skills on a fresh clone."""

import csv
import json
import shutil

import pytest

from tests.conftest import ROOT, run_entry

ZOO = ROOT / "zoo"
ENTRIES = json.loads((ZOO / "entries.json").read_text()) if (ZOO / "entries.json").exists() else {}
AGENTS = [name for name in ENTRIES if name != "student"]
EPISODES = 3


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_the_zoo_holds_every_recommended_preset_and_the_three_skills():
    assert set(AGENTS) >= {"cartpole", "acrobot", "pendulum", "cartpole_v1", "move2beacon", "collect_mineral_shards",
                           "defeat_roaches", "skill_beacon", "skill_shards", "skill_roaches"}
    assert "student" in ENTRIES
    size = sum(f.stat().st_size for f in ZOO.rglob("*") if f.is_file())
    assert size < 20e6, f"zoo/ is {size / 1e6:.1f} MB"


@pytest.mark.parametrize("name", AGENTS)
def test_a_zoo_agent_plays_its_documented_test_episodes_again(tmp_path, name):
    """The first test episodes of evaluate.py on the zoo's seeds are those its README's score came from."""
    run = tmp_path / name
    shutil.copytree(ZOO / name, run)  # evaluate.py writes into the run it tests: a copy
    documented = rows(run / "results" / "evaluations.csv")[:EPISODES]
    run_entry("evaluate.py", f"run={run}", f"episodes={EPISODES}", "seed=20000", "progress=false")
    again = rows(run / "results" / "evaluations.csv")
    column = "score" if ENTRIES[name]["unit"] == "game score" else "return"
    assert [float(r[column]) for r in again] == [float(r[column]) for r in documented]


def test_the_hierarchy_trains_on_the_zoos_skills_and_student(tmp_path):
    for preset in ("hdrln_array", "hdrln_distilled"):
        run = tmp_path / preset
        run_entry("train.py", f"experiment={preset}", "train.max_steps=640", "agent.learning_starts=320",
                  "env.num_envs=4", "train.progress=false", f"hydra.run.dir={run}", timeout=600)
        assert (run / "checkpoints" / "latest.pt").exists()
