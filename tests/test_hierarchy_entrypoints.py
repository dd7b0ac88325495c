"""Smoke tests of the hierarchical path: train.py agent=hdrln (DSN array, distilled) and distill.py."""

import csv

import numpy as np
import torch
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from sc2hrl.networks.multihead import PRIMITIVE
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.wiring.skills import build_skills, load_student
from tests.conftest import DISTILL_TINY, run_entry

HDRLN_TINY = ["agent=hdrln", "env=complex_domain", "env.observation.height=32", "env.observation.width=32",
              "env.game_steps_per_episode=480", "train.episodes=3", "agent.learning_starts=30",
              "agent.batch_size=16", "replay.capacity=500", "train.progress=false"]


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_train_hdrln_with_a_dsn_array_then_evaluate(skill_runs, tmp_path):
    run = tmp_path / "hdrln"
    run_entry("train.py", *HDRLN_TINY, f"agent.skills.runs=[{skill_runs['beacon']},{skill_runs['roaches']}]",
              f"hydra.run.dir={run}")
    state = ckpt.load(run / "checkpoints" / "latest.pt")["agent"]
    assert state["options"] == ["move_up", "move_right", "move_down", "move_left", "beacon", "enemies"]
    assert state["controller"]["policy"]["updates"] > 0 and state["controller"]["episodes"] == 3
    events = EventAccumulator(str(run / "tb"))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    assert {"options/choice_beacon", "options/choice_move_up", "episode/score"} <= tags
    assert any(t.startswith("options/length_") for t in tags)
    # with a test epsilon: a random option per decision (HDRLNAgent.with_test_epsilon)
    proc = run_entry("evaluate.py", f"run={run}", "episodes=2", "num_envs=2", "epsilon=0.5",
                     f"hydra.run.dir={tmp_path / 'eval'}")
    assert len(rows(run / "results" / "evaluations.csv")) == 2 and "latest.pt" in proc.stdout


def test_train_hdrln_with_the_distilled_network(skill_runs, tmp_path):
    run = tmp_path / "distilled"
    run_entry("train.py", *HDRLN_TINY, "agent.skills.kind=distilled", f"agent.skills.student={skill_runs['student']}",
              "agent.primitives.directions=0", f"hydra.run.dir={run}")
    state = ckpt.load(run / "checkpoints" / "latest.pt")["agent"]
    assert state["options"] == ["beacon_head0", "enemies_head1"]
    assert state["controller"]["policy"]["updates"] > 0
    # the same on the batched engine core: 4 worlds, the options read the screens from its infos
    batched = tmp_path / "batched"
    run_entry("train.py", *HDRLN_TINY, "agent.skills.kind=distilled", f"agent.skills.student={skill_runs['student']}",
              "env.batched=true", "env.num_envs=4", f"hydra.run.dir={batched}")
    state = ckpt.load(batched / "checkpoints" / "latest.pt")["agent"]
    assert state["options"][-2:] == ["beacon_head0", "enemies_head1"] and state["episodes"] >= 3
    assert state["controller"]["policy"]["updates"] > 0
    # evaluate batched=true: one test episode per world of one batched core, the same twice
    scores = []
    for k in range(2):
        run_entry("evaluate.py", f"run={batched}", "episodes=3", "batched=true", f"hydra.run.dir={tmp_path / f'e{k}'}")
        evals = rows(tmp_path / f"e{k}" / "evaluations.csv")
        assert len(evals) == 3 and all(int(r["length"]) >= 1 for r in evals)
        scores.append([r["score"] for r in evals])
    assert scores[0] == scores[1]


def test_the_students_primitive_head_as_an_option_on_the_complex_domain(skill_runs, tmp_path):
    """A student distilled with its primitive-action head; HDRLN offers that head as one more option
    (last), acting for one step per choice through its first teacher's observation and actions."""
    student = tmp_path / "student"
    run_entry("distill.py", f"skills=[{skill_runs['beacon']},{skill_runs['roaches']}]", "distill.primitive_head=true",
              *DISTILL_TINY, f"hydra.run.dir={student}")
    run = tmp_path / "hdrln"
    run_entry("train.py", *HDRLN_TINY, "agent.skills.kind=distilled", f"agent.skills.student={student}",
              "agent.skills.primitive_head=true", f"hydra.run.dir={run}")
    state = ckpt.load(run / "checkpoints" / "latest.pt")["agent"]
    assert state["options"][-3:] == ["beacon_head0", "enemies_head1", "primitive_head"]
    assert state["controller"]["policy"]["updates"] > 0
    events = EventAccumulator(str(run / "tb"))
    events.Reload()
    lengths = [e.value for e in events.Scalars("options/length_primitive_head")]  # chosen while exploring
    assert lengths and all(v == 1.0 for v in lengths)  # each choice lasted one step
    proc = run_entry("train.py", *HDRLN_TINY, "agent.skills.kind=distilled", f"agent.skills.student={skill_runs['student']}",
                     "agent.skills.primitive_head=true", f"hydra.run.dir={tmp_path / 'no'}", check=False)
    assert proc.returncode == 2 and "has no primitive-action head" in proc.stderr


def test_distill_writes_a_student_and_grows_it(skill_runs, tmp_path):
    student = skill_runs["student"]
    assert (student / "checkpoints" / "student.pt").is_file() and (student / ".hydra" / "config.yaml").is_file()
    table = rows(student / "results" / "distill.csv")
    assert [r["map"] for r in table] == ["MoveToBeacon", "DefeatRoaches"]
    assert list((student / "tb").glob("events.out.tfevents.*"))
    assert "| 1 | DefeatRoaches |" in (student / "results" / "distill.md").read_text()
    grown = tmp_path / "grown"
    run_entry("distill.py", f"student={student}", f"skills=[{skill_runs['beacon']}]", "distill.freeze_trunk=true",
              *DISTILL_TINY, f"hydra.run.dir={grown}")
    after = rows(grown / "results" / "distill.csv")
    assert [r["new"] for r in after] == ["False", "False", "True"]
    for r in after[:2]:  # a frozen trunk and untouched heads: exactly the same greedy actions as before
        assert r["agreement"] == r["agreement_before"]


def test_hdrln_errors_are_one_line(tmp_path):
    proc = run_entry("train.py", *HDRLN_TINY, "agent.skills.runs=[does/not/exist]", f"hydra.run.dir={tmp_path / 'r'}",
                     check=False)
    assert proc.returncode == 2 and proc.stderr.strip().startswith("error: run:")
    proc = run_entry("distill.py", "skills=[does/not/exist]", f"hydra.run.dir={tmp_path / 'd'}", check=False)
    assert proc.returncode == 2 and proc.stderr.strip().startswith("error: run:")


def test_distill_toy_problem_teachers_into_one_mlp_student(tmp_path):
    """CartPole, Acrobot and Pendulum (one normalised 3-action space, observations of 4, 6 and 3
    numbers) distilled into one zero-padded MLP trunk with a head per problem, each head tested on
    its own problem; toy runs and the student's heads as skills of a toy HDRLN (a minigame HDRLN
    refuses them)."""
    runs = []
    for problem in ("cartpole", "acrobot", "pendulum"):
        run = tmp_path / problem
        run_entry("train.py", f"env={problem}", "train.episodes=2", "agent.learning_starts=50", "agent.batch_size=16",
                  "replay.capacity=2000", "train.progress=false", "eval.every_episodes=0", "train.model_save_period=2",
                  "env.max_episode_steps=200", f"hydra.run.dir={run}")
        runs.append(run)
    student = tmp_path / "student"
    run_entry("distill.py", f"skills=[{','.join(map(str, runs))}]", "network.kind=mlp", "network.hidden=[32]",
              "distill.primitive_head=true", *DISTILL_TINY, f"hydra.run.dir={student}")
    table = rows(student / "results" / "distill.csv")
    problems = ["sc2hrl/ToyCartPole-v0", "sc2hrl/ToyAcrobot-v0", "sc2hrl/ToyPendulum-v0"]
    assert [r["map"] for r in table] == problems * 2  # the own heads, then the primitive head on each problem
    assert [r["head"] for r in table] == ["0", "1", "2"] + ["primitive"] * 3
    assert all(r["student_score"] != "" and r["teacher_score"] != "" for r in table)
    assert [r["teacher_score"] for r in table[3:]] == [r["teacher_score"] for r in table[:3]]
    state = ckpt.load(student / "checkpoints" / "student.pt")
    assert state["spec"]["in_shape"] == [6] and [h["n_actions"] for h in state["spec"]["heads"]] == [3, 3, 3]
    assert state["spec"]["primitive"] == {"n_actions": 3, "grid": None}
    proc = run_entry("train.py", *HDRLN_TINY, f"agent.skills.runs=[{runs[0]}]", f"hydra.run.dir={tmp_path / 'h'}",
                     check=False)
    assert proc.returncode == 2 and "must be a minigame run" in proc.stderr
    # toy problems as skills of a toy HDRLN: the CartPole run, and the student's CartPole head
    toy_hdrln = ["agent=hdrln_toy", "env=cartpole", "env.max_episode_steps=200", "train.episodes=4",
                 "agent.learning_starts=50", "agent.batch_size=16", "replay.capacity=2000", "train.progress=false",
                 "eval.every_episodes=0"]
    run_entry("train.py", *toy_hdrln, f"agent.skills.runs=[{runs[0]}]", f"hydra.run.dir={tmp_path / 'ta'}")
    state = ckpt.load(tmp_path / "ta" / "checkpoints" / "latest.pt")["agent"]
    assert state["options"] == ["action_0", "action_1", "action_2", "cartpole_0"]
    assert state["controller"]["policy"]["updates"] > 0
    run_entry("train.py", *toy_hdrln, "agent.skills.kind=distilled", f"agent.skills.student={student}",
              "agent.primitives.directions=0", f"hydra.run.dir={tmp_path / 'td'}")
    assert ckpt.load(tmp_path / "td" / "checkpoints" / "latest.pt")["agent"]["options"] == ["head0"]
    # the student's primitive-action head as one more option, one step per choice
    run_entry("train.py", *toy_hdrln, "agent.skills.kind=distilled", f"agent.skills.student={student}",
              "agent.primitives.directions=0", "agent.skills.primitive_head=true", f"hydra.run.dir={tmp_path / 'tp'}")
    state = ckpt.load(tmp_path / "tp" / "checkpoints" / "latest.pt")["agent"]
    assert state["options"] == ["head0", "primitive_head"] and state["controller"]["policy"]["updates"] > 0
    skills = build_skills("distilled", student=str(student), primitive_head=True, geometry=None,
                          toy=((4,), 3, "sc2hrl/ToyCartPole-v0"))
    prim = skills[-1]
    assert [s.name for s in skills] == ["head0", "primitive_head"] and prim.max_steps == 1
    net, _ = load_student(student)
    obs = np.random.default_rng(0).normal(size=(16, 4)).astype(np.float32)
    with torch.no_grad():
        expected = net(torch.as_tensor(obs), PRIMITIVE).argmax(dim=1).tolist()
    assert prim.act_batch([{}] * 16, obs) == expected  # the primitive head's greedy actions
    assert prim.terminated({}, 1)  # one step per choice
    proc = run_entry("train.py", *toy_hdrln, "agent.skills.kind=array", f"agent.skills.runs=[{runs[0]}]",
                     "agent.skills.primitive_head=true", f"hydra.run.dir={tmp_path / 'tq'}", check=False)
    assert proc.returncode == 2 and "primitive_head=true needs agent.skills.kind=distilled" in proc.stderr
    proc = run_entry("train.py", *toy_hdrln, f"agent.skills.runs=[{runs[1]}]", f"hydra.run.dir={tmp_path / 'tx'}",
                     check=False)
    assert proc.returncode == 2 and "trained on the same problem" in proc.stderr
