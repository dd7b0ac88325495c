"""Multi-seed aggregation of a multirun's learning curves."""

import pandas as pd
import yaml

from sc2hrl.sweeps import aggregate


def fake_run(root, num, overrides, returns):
    run = root / str(num)
    (run / ".hydra").mkdir(parents=True)
    (run / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(overrides))
    (run / "results").mkdir()
    pd.DataFrame({"episode": range(1, len(returns) + 1), "step": 0, "return": returns, "length": 1,
                  "epsilon": 0.5, "loss": 0.0, "wall_time": 0.0}).to_csv(run / "results" / "episodes.csv", index=False)
    return run


def test_seeds_are_averaged_per_configuration(tmp_path):
    fake_run(tmp_path, 0, ["seed=0", "optim.lr=0.001"], [1.0, 2.0, 3.0])
    fake_run(tmp_path, 1, ["seed=1", "optim.lr=0.001"], [3.0, 4.0])  # stopped early
    fake_run(tmp_path, 2, ["seed=0", "optim.lr=0.01"], [0.0, 0.0, 0.0])
    assert aggregate.main([str(tmp_path), "--window", "1"]) == 0
    curves = pd.read_csv(tmp_path / "aggregate" / "learning_curve.csv")
    lr3 = curves[curves.group == "optim.lr=0.001"]
    assert lr3["episode"].tolist() == [1, 2] and lr3["mean"].tolist() == [2.0, 3.0]
    assert lr3["std"].tolist() == [1.0, 1.0] and lr3["n"].tolist() == [2, 2]
    assert curves[curves.group == "optim.lr=0.01"]["n"].tolist() == [1, 1, 1]
    assert (tmp_path / "aggregate" / "learning_curve.png").stat().st_size > 0


def test_moving_average_smooths_each_run(tmp_path):
    run = fake_run(tmp_path, 0, ["seed=0"], [0.0, 2.0, 4.0])
    assert aggregate.load_curve(run, eval_curve=False, window=2).tolist() == [0.0, 1.0, 3.0]
    assert aggregate.group_of(run) == ""


def test_a_trial_the_sweeper_discarded_is_left_out(tmp_path):
    fake_run(tmp_path, 0, ["seed=0"], [1.0, 2.0])
    cut = fake_run(tmp_path, 1, ["seed=1"], [9.0])  # interrupted, redone as trial 2
    (cut / aggregate.DISCARDED_MARK).write_text("interrupted: KeyboardInterrupt\n")
    fake_run(tmp_path, 2, ["seed=1"], [3.0, 4.0])
    assert [r.name for r in aggregate.find_runs(tmp_path)] == ["0", "2"]
