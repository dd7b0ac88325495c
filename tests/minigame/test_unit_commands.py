"""``action_space.unit_commands``: the hierarchical agent's env also takes commands for one unit in turn.

A DSN array skill trained with ``action_space.per_unit=true`` (the per-unit CollectMineralShards agent)
commands the marine in turn alone; the complex domain's controller and its other skills command the army.
"""

import numpy as np
import pytest
import torch

from sc2hrl.agents.skills import PolicySkill
from sc2hrl.envs import observations as ob
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.minigame import make_minigame
from sc2hrl.envs.target_actions import TargetActions
from sc2hrl.runs import checkpoints as ckpt
from sc2hrl.wiring.skills import array_skills, build_skills, load_q_network, turn_marks
from tests.conftest import SKILL_TINY, run_entry
from tests.minigame.test_per_unit import marines

MOVE, ATTACK = 331, 12


def complex_batched(n=1, seed=3):
    return BatchedMinigameEnv("ComplexDomain", n, action_space=TargetActions(unit_commands=True),
                              observation=ob.UnitChannels(32, 32), seed=seed, info_screen=True)


def complex_facade():
    return make_minigame("ComplexDomain", use_feature_units=True, action_space=TargetActions(unit_commands=True),
                         observation=ob.UnitChannels(32, 32), info_screen=True)


def test_unit_commands_double_the_space_and_map_back():
    space = TargetActions().bind(ob.ScreenGeometry(64))
    both = TargetActions(unit_commands=True).bind(ob.ScreenGeometry(64))
    assert both.n == 2 * space.n and both.army_n == space.n
    for function in (MOVE, ATTACK):
        army, unit = both.index_of(function, (20, 30)), both.index_of(function, (20, 30), unit=True)
        assert unit == army + space.n and not both.is_unit(army) and both.is_unit(unit)
        assert both.function_of(unit) == both.function_of(army) == function
        assert both.target(unit, None) == both.target(army, None) == (20, 30)
    with pytest.raises(ValueError, match="unit_commands=true"):
        space.index_of(MOVE, (20, 30), unit=True)


def test_a_unit_command_moves_the_unit_in_turn_alone_and_the_army_is_reselected_after_it():
    env = complex_batched()
    _, info = env.reset(seed=3)
    world, actions = env.world, env.actions
    own = marines(world)
    assert len(own) == 5 and world.selected[0, own].all()
    loops = world.game_loop[0]
    _, _, _, _, info = env.step(np.array([actions.index_of(MOVE, (20, 20))]))  # the army, all selected: no loop
    assert world.game_loop[0] == loops + 8 and world.selected[0, own].all()
    for turn in range(2):  # the first two marines in the order of their tags, one each
        loops, orders = world.game_loop[0], world.opos[0, own].copy()
        unit_xy = info["unit_xy"][0]
        _, _, _, _, info = env.step(np.array([actions.index_of(MOVE, (50, 40), unit=True)]))
        assert world.selected[0, own].tolist() == [i == turn for i in range(5)]
        assert world.game_loop[0] == loops + 1 + 8  # select_point, then the move
        moved = np.flatnonzero(~np.all(world.opos[0, own] == orders, axis=(1, 2)))
        assert moved.tolist() == [turn] and info["unit_xy"][0] != unit_xy
        assert len(info["others_xy"][0]) == 4
    loops = world.game_loop[0]
    env.step(np.array([actions.index_of(ATTACK, (30, 30))]))  # the army again: select_army first
    assert world.selected[0, own].all() and world.game_loop[0] == loops + 1 + 8


def test_the_facade_and_the_batched_core_play_the_same_mixed_episode():
    facade, batched = complex_facade(), complex_batched()
    obs_f, info_f = facade.reset(seed=3)
    obs_b, info_b = batched.reset(seed=3)
    rng, actions, units, episodes = np.random.default_rng(0), batched.actions, 0, 1
    for _ in range(80):
        assert np.array_equal(obs_f, obs_b[0])
        assert info_f["unit_xy"] == info_b["unit_xy"][0] and info_f["army_xy"] == info_b["army_xy"][0]
        unit = bool(rng.random() < 0.6)
        units += unit
        a = actions.index_of(MOVE, (int(rng.integers(15, 50)), int(rng.integers(15, 50))), unit=unit)
        obs_f, _, term, trunc, info_f = facade.step(a)
        obs_b, _, _, _, info_b = batched.step(np.array([a]))
        assert info_f["score"] == info_b["score"][0]
        assert info_f["game_loop"] == batched.world.game_loop[0]
        if term or trunc:  # the next episode on both
            obs_f, info_f = facade.reset(seed=3 + episodes)
            obs_b, info_b = batched.reset(seed=3 + episodes)
            episodes += 1
    assert units > 30


def test_unit_commands_on_the_facade_need_feature_units():
    env = make_minigame("ComplexDomain", action_space=TargetActions(unit_commands=True))
    with pytest.raises(ValueError, match="env.use_feature_units=true"):
        env.reset(seed=0)


@pytest.fixture(scope="module")
def per_unit_skill(tmp_path_factory):
    """A tiny per-unit CollectMineralShards run (grid, distance turn channels): a skill, not judged."""
    run = tmp_path_factory.mktemp("per_unit") / "shards"
    run_entry("train.py", "experiment=ablations/skill_shards", "action_space.per_unit=true", "env.use_feature_units=true",
              "env.channels=[turn_distance]", *SKILL_TINY, f"hydra.run.dir={run}")
    return run


def test_a_per_unit_run_is_a_dsn_array_skill_that_commands_the_unit_in_turn(per_unit_skill):
    cfg, base, network = load_q_network(per_unit_skill)
    marks = turn_marks(cfg, base)
    assert marks is not None and marks.n == 2
    c, h, w = base.observation_space.shape  # the turn channels after the observation
    assert network(torch.zeros(1, c + 2, h, w)).shape == (1, base.action_space.n)
    skill, = array_skills([per_unit_skill], [], "latest", 40, 0.0, ob.ScreenGeometry(64), "cpu", 0)
    assert isinstance(skill, PolicySkill) and skill.commands_units and skill.objective == "shards"
    env = complex_batched()
    _, infos = env.reset(seed=5)
    info = {k: v[0] for k, v in infos.items() if k != "score"} | {"screen": infos["screen"][0]}
    function, pixel, unit = skill.act(info)
    assert unit is True and function == MOVE
    assert env.actions.is_unit(env.actions.index_of(function, pixel, unit=True))
    # its network reads the channels of the unit in turn: another unit in turn, another observation
    other = dict(info, unit_xy=info["others_xy"][0], others_xy=[info["unit_xy"], *info["others_xy"][1:]])
    assert not np.array_equal(skill._obs(info), skill._obs(other))
    with pytest.raises(ValueError, match="unit_commands=true"):
        skill.act({"screen": info["screen"], "army_xy": info["army_xy"]})


def test_hdrln_with_a_per_unit_skill_needs_unit_commands_and_trains_with_them(per_unit_skill, tmp_path):
    from tests.test_hierarchy_entrypoints import HDRLN_TINY, rows

    proc = run_entry("train.py", *HDRLN_TINY, f"agent.skills.runs=[{per_unit_skill}]",
                     f"hydra.run.dir={tmp_path / 'refused'}", check=False)
    assert proc.returncode != 0 and "action_space.unit_commands=true" in proc.stderr + proc.stdout
    run = tmp_path / "units"
    run_entry("train.py", *HDRLN_TINY, f"agent.skills.runs=[{per_unit_skill}]", "action_space.unit_commands=true",
              "env.use_feature_units=true", "env.batched=true", "env.num_envs=4", f"hydra.run.dir={run}")
    assert len(rows(run / "results" / "episodes.csv")) >= 3
    run_entry("evaluate.py", f"run={run}", "episodes=2", "num_envs=2", f"hydra.run.dir={tmp_path / 'eval'}")
    assert len(rows(run / "results" / "evaluations.csv")) == 2


def test_a_student_zero_pads_the_turn_channels_of_the_whole_army_teachers_states():
    from sc2hrl.networks.multihead import MultiHeadNet

    net = MultiHeadNet((5, 8, 8), [{"n_actions": 64}], channels=(4,), kernels=(3,))
    x = torch.rand(2, 3, 8, 8)
    padded = torch.cat([x, torch.zeros(2, 2, 8, 8)], dim=1)
    assert torch.equal(net(x), net(padded))
    assert not torch.equal(net(padded), net(torch.cat([x, torch.ones(2, 2, 8, 8)], dim=1)))


def test_distil_a_per_unit_teacher_beside_a_whole_army_one_and_run_its_head_as_a_skill(per_unit_skill, tmp_path):
    from sc2hrl.wiring.skills import load_student
    from tests.conftest import DISTILL_TINY
    from tests.test_hierarchy_entrypoints import HDRLN_TINY

    beacon, student = tmp_path / "beacon", tmp_path / "student"
    run_entry("train.py", "experiment=ablations/skill_beacon", *SKILL_TINY, f"hydra.run.dir={beacon}")
    run_entry("distill.py", f"skills=[{beacon},{per_unit_skill}]", *DISTILL_TINY, f"hydra.run.dir={student}")
    net, state = load_student(student)
    beacon_shape = load_q_network(beacon)[1].observation_space.shape
    assert net.in_shape == (beacon_shape[0] + 2, *beacon_shape[1:])  # the turn channels after the observation
    skills = build_skills("distilled", student=str(student), geometry=ob.ScreenGeometry(64))
    assert [s.commands_units for s in skills] == [False, True]
    run = tmp_path / "hdrln"
    run_entry("train.py", *HDRLN_TINY, "agent.skills.kind=distilled", f"agent.skills.student={student}",
              "action_space.unit_commands=true", "env.use_feature_units=true", f"hydra.run.dir={run}")
    assert ckpt.load(run / "checkpoints" / "latest.pt")["agent"]["options"][-2:] == ["beacon_head0", "shards_head1"]
