"""Smoke, resume, determinism, interrupt and sweep tests of train.py / evaluate.py."""

import csv
import signal
import subprocess
import sys
import time

import pytest
import torch

from sc2hrl.runs import checkpoints as ckpt
from tests.conftest import ROOT, TINY, run_entry


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_train_smoke_really_optimises(tiny_run):
    state = ckpt.load(tiny_run / "checkpoints" / "latest.pt")
    assert state["agent"]["policy"]["updates"] > 0
    assert state["agent"]["episodes"] == 8
    for name in (".hydra/config.yaml", "checkpoints/ep_000004.pt", "checkpoints/ep_000008.pt",
                 "checkpoints/best.pt", "results/episodes.csv", "results/train_evaluations.csv",
                 "results/training.png"):
        assert (tiny_run / name).is_file(), name
    assert list((tiny_run / "tb").glob("events.out.tfevents.*"))
    episodes = rows(tiny_run / "results" / "episodes.csv")
    assert len(episodes) == 8 and {"return", "length", "epsilon", "loss", "wall_time"} <= set(episodes[0])
    assert any(r["loss"] not in ("", "nan") for r in episodes)
    assert len(rows(tiny_run / "results" / "train_evaluations.csv")) == 2


def test_evaluate_smoke(tiny_run, tmp_path):
    proc = run_entry("evaluate.py", f"run={tiny_run}", "episodes=3", "checkpoint=all", "num_envs=2",
                     f"hydra.run.dir={tmp_path / 'eval'}")
    results = tiny_run / "results"
    for name in ("evaluations.csv", "progression.png", "reward_histogram.png"):
        assert (results / name).is_file() and (tmp_path / "eval" / name).is_file()
    evals = rows(results / "evaluations.csv")
    assert {r["checkpoint"] for r in evals} == {"ep_000004.pt", "ep_000008.pt"}  # latest == ep 8, not repeated
    assert len(evals) == 6
    assert "ep_000008.pt" in proc.stdout
    best = run_entry("evaluate.py", f"run={tiny_run}", "episodes=2", "checkpoint=best",
                     f"hydra.run.dir={tmp_path / 'eval2'}")
    assert "best.pt" in best.stdout


def test_load_acting_agent_restores_the_chosen_checkpoint(tiny_run):
    from sc2hrl.config.run_config import load_run_config
    from sc2hrl.wiring.agents import load_acting_agent
    from sc2hrl.wiring.envs import build_env

    run_dir, cfg = load_run_config(tiny_run)
    env = build_env(cfg)
    for which, name in (("ep_000004.pt", "ep_000004.pt"), ("latest", "latest.pt")):
        agent, path = load_acting_agent(run_dir, cfg, env, which)
        assert path.name == name and not agent.learning and agent.policy.replay is None
        saved = ckpt.load(path)["agent"]
        assert agent.steps == saved["steps"] and agent.episodes == saved["episodes"]
        weights = agent.policy.network.state_dict()
        assert all(torch.equal(v, saved["policy"]["network"][k]) for k, v in weights.items())
    (run_dir / "checkpoints" / "best.pt").unlink(missing_ok=True)
    _, path = load_acting_agent(run_dir, cfg, env, "best")  # best falls back to latest
    assert path.name == "latest.pt"
    with pytest.raises(FileNotFoundError):
        load_acting_agent(run_dir, cfg, env, "best", best_falls_back=False)
    env.close()


def test_evaluate_batched_needs_a_minigame_run(tiny_run, tmp_path):
    proc = run_entry("evaluate.py", f"run={tiny_run}", "batched=true", f"hydra.run.dir={tmp_path / 'e'}", check=False)
    assert proc.returncode == 2 and "batched=true" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.parametrize("run", ["does/not/exist", "."])
def test_evaluate_bad_run_dir_is_one_line(tmp_path, run):
    proc = run_entry("evaluate.py", f"run={run}", f"hydra.run.dir={tmp_path / 'e'}", check=False)
    assert proc.returncode == 2
    assert proc.stderr.strip().startswith("error: run:") and "Traceback" not in proc.stderr


def test_resume_continues_exactly(tmp_path):
    common = [*TINY, "train.save_replay=true", "seed=3"]
    straight = tmp_path / "straight"
    run_entry("train.py", *common, f"hydra.run.dir={straight}")
    split = tmp_path / "split"
    run_entry("train.py", *common, "train.episodes=4", f"hydra.run.dir={split}")
    run_entry("train.py", f"resume={split}", "train.episodes=8", f"hydra.run.dir={tmp_path / 'resume_log'}")
    a, b = rows(straight / "results" / "episodes.csv"), rows(split / "results" / "episodes.csv")
    assert [r["episode"] for r in b] == [str(i) for i in range(1, 9)]
    assert [(r["return"], r["loss"]) for r in a] == [(r["return"], r["loss"]) for r in b]
    assert ckpt.load(split / "checkpoints" / "latest.pt")["agent"]["episodes"] == 8


def test_same_seed_same_losses_and_returns(tmp_path):
    for name in ("a", "b"):
        run_entry("train.py", *TINY, "seed=11", f"hydra.run.dir={tmp_path / name}")
    a, b = rows(tmp_path / "a" / "results" / "episodes.csv"), rows(tmp_path / "b" / "results" / "episodes.csv")
    assert [(r["return"], r["loss"], r["mean_q"]) for r in a] == [(r["return"], r["loss"], r["mean_q"]) for r in b]
    run_entry("train.py", *TINY, "seed=12", f"hydra.run.dir={tmp_path / 'c'}")
    c = rows(tmp_path / "c" / "results" / "episodes.csv")
    assert [r["loss"] for r in a] != [r["loss"] for r in c]


@pytest.mark.slow
def test_sigint_exits_cleanly_with_a_checkpoint(tmp_path):
    run = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, str(ROOT / "train.py"), "train.episodes=100000",
                             "agent.learning_starts=50", "train.progress=false", f"hydra.run.dir={run}"],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    csv_path = run / "results" / "episodes.csv"
    deadline = time.time() + 120
    while time.time() < deadline and not (csv_path.exists() and len(csv_path.read_text().splitlines()) > 5):
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert "Traceback" not in err and "SIGINT: stopping" in err
    state = ckpt.load(run / "checkpoints" / "latest.pt")
    assert state["agent"]["episodes"] >= 5 and state["agent"]["steps"] > 50


def test_basic_multirun_sweep(tmp_path):
    sweep = tmp_path / "sweep"
    run_entry("train.py", "-m", "optim.lr=1e-4,2e-4", *TINY, f"hydra.sweep.dir={sweep}")
    for job, lr in (("0", 1e-4), ("1", 2e-4)):
        assert (sweep / job / "checkpoints" / "latest.pt").is_file()
        assert (sweep / job / "results" / "episodes.csv").is_file()
        assert f"lr: {lr}" in (sweep / job / ".hydra" / "config.yaml").read_text()


def test_vectorised_collection_counts_every_env(tmp_path):
    from hydra import compose, initialize_config_dir

    from sc2hrl.config.store import register_configs
    from sc2hrl.loops.train import Trainer
    from sc2hrl.wiring.agents import build_agent
    from sc2hrl.wiring.envs import build_env, build_vector_env

    register_configs()  # the schemas the agent options extend (train.py registers them at import)
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("train", overrides=[*TINY, "env.num_envs=4", "train.episodes=12"])
    run = tmp_path / "run"
    env = build_vector_env(cfg)
    agent = build_agent(cfg, env, torch.device("cpu"))
    Trainer(agent, env, lambda: build_env(cfg), cfg, run).run()
    state = ckpt.load(run / "checkpoints" / "latest.pt")
    episodes = rows(run / "results" / "episodes.csv")
    assert len(episodes) == 12 and state["agent"]["episodes"] == 12
    assert state["agent"]["policy"]["updates"] > 0
    # 4 envs step together: the step counter moves in multiples of 4
    assert all(int(r["step"]) % 4 == 0 for r in episodes)
    # the replay holds every env's transitions (capacity 2000 not reached)
    assert len(agent.policy.replay) == agent.steps >= int(episodes[-1]["step"])


def test_evaluate_accepts_run_made_before_a_schema_key_was_added(tiny_run, tmp_path):
    config = tiny_run / ".hydra" / "config.yaml"
    config.write_text(config.read_text().replace("  n_step: 1\n", ""))  # as written by an older version
    assert "\n  n_step:" not in config.read_text()  # (agent.pretrain_steps holds the letters n_step)
    run_entry("evaluate.py", f"run={tiny_run}", "episodes=1", f"hydra.run.dir={tmp_path / 'e'}")


def test_eval_stop_above_ends_training_early(tmp_path):
    run = tmp_path / "run"
    proc = run_entry("train.py", *TINY, "eval.every_episodes=2", "eval.episodes=1", "eval.stop_above=0",
                     f"hydra.run.dir={run}")
    assert ckpt.load(run / "checkpoints" / "latest.pt")["agent"]["episodes"] == 2
    assert "eval.stop_above=0" in proc.stderr


def test_fresh_run_refuses_a_directory_holding_a_run(tiny_run):
    proc = run_entry("train.py", *TINY, f"hydra.run.dir={tiny_run}", check=False)
    assert proc.returncode == 2 and "already holds a run" in proc.stderr and "resume=" in proc.stderr


def test_resume_refuses_to_switch_a_config_group(tiny_run, tmp_path):
    proc = run_entry("train.py", f"resume={tiny_run}", "env=acrobot", f"hydra.run.dir={tmp_path / 'r'}", check=False)
    assert proc.returncode == 2 and "cannot switch config group 'env'" in proc.stderr
    assert "ToyCartPole" in (tiny_run / ".hydra" / "config.yaml").read_text()  # the run is left as it was


def test_evaluate_with_a_test_epsilon(tiny_run):
    out = tiny_run / "eval_eps"
    run_entry("evaluate.py", f"run={tiny_run}", "episodes=3", "epsilon=1.0", "progress=false", f"hydra.run.dir={out}")
    with open(out / "evaluations.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 3 and all(float(r["return"]) < 200 for r in rows)  # uniform actions topple CartPole soon


@pytest.mark.parametrize("key", ["mask_own_cell", "mask_off_objective"])
def test_evaluate_masks_the_cells_of_minigame_runs_only(tiny_run, key):
    proc = run_entry("evaluate.py", f"run={tiny_run}", "episodes=1", f"{key}=true", "progress=false",
                     f"hydra.run.dir={tiny_run / 'eval_mask'}", check=False)
    assert proc.returncode == 2 and f"{key}= tests minigame runs" in proc.stderr


def test_eval_every_steps_evaluates_at_the_first_episode_end_past_each_period_and_resumes_exactly(tmp_path):
    """``eval.every_steps=N``: one evaluation at the first episode end at or past each multiple of N env
    steps (best.pt from them), none by episodes with ``eval.every_episodes=0``; a resume keeps the
    periods already evaluated, so a split run evaluates where the straight one does."""
    common = [*TINY, "train.save_replay=true", "seed=5", "eval.every_episodes=0", "eval.every_steps=60",
              "eval.episodes=1"]
    straight, split = tmp_path / "straight", tmp_path / "split"
    run_entry("train.py", *common, f"hydra.run.dir={straight}")
    run_entry("train.py", *common, "train.episodes=4", f"hydra.run.dir={split}")
    run_entry("train.py", f"resume={split}", "train.episodes=8", f"hydra.run.dir={tmp_path / 'resume_log'}")
    ends = [int(r["step"]) for r in rows(straight / "results" / "episodes.csv")]
    expected, marks = [], 0
    for step in ends:
        if step // 60 > marks:
            expected.append(step)
            marks = step // 60
    assert len(expected) >= 2 and ends[-1] // 60 >= 2  # the run crosses at least two periods
    got = [int(r["step"]) for r in rows(straight / "results" / "train_evaluations.csv")]
    assert got == expected
    assert (straight / "checkpoints" / "best.pt").exists()
    assert [r["step"] for r in rows(split / "results" / "train_evaluations.csv")] == [str(s) for s in expected]
