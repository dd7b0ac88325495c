"""benchmarks/hierarchy.py's tables at equal total env steps, from a hand-made series."""

import json
import sys

import pytest

from tests.conftest import ROOT

sys.path.insert(0, str(ROOT / "benchmarks"))
import hierarchy  # noqa: E402


def seed(array_score, flat_score, skill_wall=100):
    skills = {name: {"mean": 1.0, "std": 0.0, "steps": steps, "episodes": 1, "wall_s": skill_wall}
              for name, steps in (("beacon", 1000), ("shards", 2000), ("roaches", 3000))}
    return {"skills": skills, "runs": {"array": {"mean": array_score, "std": 2.0, "wall_s": 50, "steps": [400, 800]}},
            "total": {"flat_ppo": {"mean": flat_score, "wall_s": 70, "steps": [3000, 6800], "budget": 6800}}}


def test_the_hierarchy_counts_its_skills_steps_and_wall_and_is_compared_by_the_ratio_of_means():
    saved = {"0": seed(30.0, 10.0), "1": seed(20.0, 10.0)}
    assert hierarchy.skill_steps(saved["0"]) == 6000
    text = hierarchy.total_table(saved, ["0", "1"])
    array_row, flat_row = [line for line in text.splitlines() if line.startswith("| ") and "seeds" not in line]
    # the array: 800 controller steps + 6000 skill steps; 50 s + 3 x 100 s of skills; mean 25
    assert "| 25.00 [" in array_row and "| 0.007M |" in array_row and "| 350 (2) |" in array_row
    # the flat arm at its own steps and wall; ratio of the means 25 / 10 (not a mean of ratios, 2.5 either way
    # here), the array better on every pair
    assert "| 10.00 [" in flat_row and "| 0.007M |" in flat_row and "| 70 (2) |" in flat_row
    assert "| 2.50 [" in flat_row and "| 1.00 [1.00, 1.00] |" in flat_row


def test_no_equal_total_run_no_table():
    saved = {"0": seed(30.0, 10.0)}
    del saved["0"]["total"]
    assert hierarchy.total_table(saved, ["0"]) == ""


def test_zoo_gives_every_seed_the_shipped_skills_and_student_without_training(monkeypatch):
    entries = json.loads((ROOT / "zoo" / "entries.json").read_text())
    monkeypatch.setattr(hierarchy, "run_entry", lambda *a, **k: pytest.fail(f"--zoo trained or distilled: {a}"))
    monkeypatch.setattr(hierarchy, "USE_ZOO", True)
    assert [hierarchy.skill_dir(s, "skill_beacon") for s in (0, 3)] == [ROOT / "zoo" / "skill_beacon"] * 2
    assert hierarchy.student_dir(4) == ROOT / "zoo" / "student"
    rows = hierarchy.skills(hierarchy.DEFAULT_SKILLS, 4, 100, True, [])
    assert {n: (r["mean"], r["steps"]) for n, r in rows.items()} == {
        n: (entries[n]["mean"], entries[n]["env_steps"]) for n in hierarchy.DEFAULT_SKILLS}
    # the equal-total budget counts the shipped skills' own env steps
    assert hierarchy.skill_steps({"skills": rows}) == sum(entries[n]["env_steps"] for n in hierarchy.DEFAULT_SKILLS)
    heads = hierarchy.distill(hierarchy.DEFAULT_SKILLS, 4, True, 100, [])  # retrain asked: the zoo's stays
    assert [h["map"] for h in heads] == ["MoveToBeacon", "CollectMineralShards", "DefeatRoaches"]
    with pytest.raises(SystemExit, match="zoo/ has no nope"):
        hierarchy.zoo_skills(("skill_beacon", "nope"))
    monkeypatch.setattr(hierarchy, "USE_ZOO", False)
    assert hierarchy.skill_dir(3, "skill_beacon") == hierarchy.RUNS / "s3" / "skill_beacon"


def test_equal_wall_tests_the_last_checkpoint_written_within_the_hierarchys_wall_time(tmp_path, monkeypatch):
    saved = {"0": seed(30.0, 10.0)}  # the hierarchy: 3 skills x 100 s + its controller's 50 s
    assert hierarchy.hierarchy_wall(saved["0"]) == 350.0
    run = tmp_path / "s0" / "hdrln_flat_ppo_total"
    (run / "results").mkdir(parents=True)
    (run / "checkpoints").mkdir()
    rows = ["episode,step,wall_time,score"] + [f"{ep},{ep * 100},{ep * 1.5},0" for ep in range(1, 401)]
    (run / "results" / "episodes.csv").write_text("\n".join(rows) + "\n")
    for ep in (100, 200, 300, 400):  # written at 150, 300, 450 and 600 s
        (run / "checkpoints" / f"ep_{ep:06d}.pt").write_bytes(b"")
    calls = []

    def fake_evaluate(*args):  # evaluate.py writes its rows into the run's results/ too
        calls.append(args)
        (run / "results" / "evaluations.csv").write_text("episode,score\n1,12\n2,14\n")

    monkeypatch.setattr(hierarchy, "RUNS", tmp_path)
    monkeypatch.setattr(hierarchy, "run_entry", fake_evaluate)
    hierarchy.equal_wall(["flat_ppo"], 0, 2, saved)
    assert "checkpoint=ep_000200.pt" in calls[0]  # 300 s <= 350 s < 450 s
    got = saved["0"]["wall"]["flat_ppo"]
    assert (got["step"], got["wall_s"], got["hierarchy_wall_s"], got["mean"]) == (20000, 300, 350, 13.0)
    text = hierarchy.wall_table(saved, ["0"])
    assert "| 0 | HDRLN, DSN array (moves + 3 trained skills), skills' training included | 350 | 0.007M | 30.00 +- 2.0 | |" in text
    assert "(ep_000200.pt) | 300 | 0.020M | 13.00 +- 1.0 | 2.31 |" in text  # 30 / 13


def test_equal_wall_refuses_a_seed_whose_skills_wall_time_was_not_recorded():
    saved = {"0": seed(30.0, 10.0, skill_wall=None)}
    assert hierarchy.hierarchy_wall(saved["0"]) is None
    with pytest.raises(SystemExit, match="wall times recorded"):
        hierarchy.equal_wall(["flat_ppo"], 0, 2, saved)
    assert hierarchy.wall_table(saved, ["0"]) == ""


def test_a_flat_run_done_within_the_hierarchys_wall_time_stands_with_its_whole_run(tmp_path, monkeypatch):
    saved = {"0": seed(30.0, 10.0)}  # 350 s; the flat arm's equal-total row: 10.0
    saved["0"]["total"]["flat_ppo"]["std"] = 3.0
    run = tmp_path / "s0" / "hdrln_flat_ppo_total"
    (run / "results").mkdir(parents=True)
    (run / "results" / "episodes.csv").write_text("episode,step,wall_time,score\n1,100,150.0,0\n2,200,300.0,0\n")
    monkeypatch.setattr(hierarchy, "RUNS", tmp_path)
    monkeypatch.setattr(hierarchy, "run_entry", lambda *a, **k: pytest.fail(f"tested again: {a}"))
    hierarchy.equal_wall(["flat_ppo"], 0, 2, saved)
    got = saved["0"]["wall"]["flat_ppo"]
    assert (got["mean"], got["step"], got["wall_s"], got["finished_first"]) == (10.0, 200, 300, True)
    assert "its whole equal-total run, done sooner (latest.pt) | 300 | 0.000M | 10.00 +- 3.0 | 3.00 |" in \
        hierarchy.wall_table(saved, ["0"])


def test_profiles_are_drawn_for_the_arms_with_three_seeds_or_more(tmp_path):
    saved = {str(s): seed(30.0 + s, 10.0) for s in range(3)}
    saved["2"]["runs"]["flat"] = {"mean": 5.0, "std": 1.0, "steps": [800], "scores": [5.0]}
    assert hierarchy.profile_arms(saved, ["0", "1", "2"]) == {"array": [30.0, 31.0, 32.0]}  # flat: one seed
    hierarchy.plot_profiles(saved, ["0", "1", "2"], tmp_path / "p.png")
    assert (tmp_path / "p.png").stat().st_size > 0
    hierarchy.plot_profiles(saved, ["0", "1"], tmp_path / "none.png")  # two seeds: no profile, no file
    assert not (tmp_path / "none.png").exists()
