"""The batched-core vector env (env.batched=true)."""

import numpy as np
import pytest
import torch

from sc2hrl.engine import MAP_NAMES
from sc2hrl.engine.render_features import unit_layers, unit_layers_batch
from sc2hrl.envs.action_spaces import CompassActions, GridActions
from sc2hrl.envs.batched import SCREEN_NAMES, BatchedMinigameEnv
from sc2hrl.envs.minigame import make_minigame
from sc2hrl.envs.objectives import ObjectiveChannels, ObjectiveMap
from sc2hrl.envs.observations import Egocentric, ScreenGeometry, UnitChannels, UnitLayer, resize_max
from sc2hrl.envs.rewards import Sparse
from sc2hrl.runs import checkpoints as ckpt
from tests.conftest import TINY, run_entry


def make(n=4, seed=0, loops=80):
    return BatchedMinigameEnv("MoveToBeacon", n, game_steps_per_episode=loops, action_space=CompassActions(8.0),
                              seed=seed)


def test_steps_truncate_at_the_time_limit_and_reset_by_mask():
    env = make()
    obs, info = env.reset(seed=0)
    assert obs.shape == (4, 1, 64, 64) and obs.dtype == np.uint8 and env.observation_space.contains(obs)
    assert set(np.unique(obs)) <= {0, 1, 3}  # empty, own marine, the neutral beacon
    for t in range(10):  # 80 loops / step_mul 8
        obs, rewards, terminated, truncated, info = env.step(np.full(4, 1))
        assert not terminated.any() and (truncated.all() == (t == 9))
        assert set(info) == {"score"} and (info["score"] >= 0).all()
    mask = np.array([True, False, True, False])
    before = obs.copy()
    obs, _ = env.reset(options={"reset_mask": mask})
    assert np.array_equal(obs[~mask], before[~mask])  # untouched worlds keep their screens


def test_compass_moves_the_marine_right():
    env = make(n=2, loops=400)
    env.reset(seed=3)
    x0 = [env._scenes[w]["army_xy"][0] for w in range(2)]
    for _ in range(3):
        env.step(np.full(2, 1))  # right
    x1 = [env._scenes[w]["army_xy"][0] for w in range(2)]
    assert all(b > a + 3 for a, b in zip(x0, x1) if a < 50)


def test_same_seed_same_worlds():
    a, b = make(seed=5), make(seed=5)
    oa, _ = a.reset(seed=5)
    ob_, _ = b.reset(seed=5)
    assert np.array_equal(oa, ob_)
    rng = np.random.default_rng(0)
    for _ in range(5):
        act = rng.integers(4, size=4)
        assert np.array_equal(a.step(act)[0], b.step(act)[0])


def test_train_py_on_the_batched_core(tmp_path):
    run = tmp_path / "run"
    run_entry("train.py", "agent=compass", "env=move2beacon", *TINY, "env.num_envs=4", "env.batched=true",
              "env.game_steps_per_episode=160", f"hydra.run.dir={run}")
    state = ckpt.load(run / "checkpoints" / "latest.pt")
    assert state["agent"]["episodes"] == 8 and state["agent"]["policy"]["updates"] > 0
    assert state["agent"]["steps"] == 8 * 20  # 4 worlds x 20 steps x 2 rounds


def _stepped_world(map_name="DefeatRoaches", n=6, steps=12, seed=1):
    """A batched env after some random attack moves (units overlapping, hit points lost)."""
    env = BatchedMinigameEnv(map_name, n, action_space=GridActions(8, 8, "Attack_screen"), seed=seed)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        env.step(rng.integers(64, size=n))
    return env


def test_batched_rendering_equals_world_by_world_rendering():
    for map_name in MAP_NAMES:
        env = _stepped_world(map_name)
        want = np.zeros_like(env._screens)
        for w in range(env.num_envs):
            unit_layers(env.world, w, 64, want[w], SCREEN_NAMES)
        got = np.full_like(env._screens, 7)  # stale values must be overwritten
        unit_layers_batch(env.world, 64, got, SCREEN_NAMES)
        assert np.array_equal(got, want), map_name
        part = np.full_like(got, 7)
        mask = np.arange(env.num_envs) % 2 == 0
        unit_layers_batch(env.world, 64, part, SCREEN_NAMES, mask)
        assert np.array_equal(part[mask], want[mask]) and (part[~mask] == 7).all()


def test_grid_noop_keeps_the_squads_attack_order():
    """One Attack_screen click on the roaches, then only no-ops: the squad keeps attacking and
    kills (+10s); no-ops alone never start a fight."""
    def run(first_click: bool) -> float:
        env = BatchedMinigameEnv("DefeatRoaches", 4, action_space=GridActions(20, 20, "Attack_screen", noop=True),
                                 observation=ObjectiveChannels("enemies", 20, 20), seed=3)
        obs, _ = env.reset(seed=3)
        noop = np.full(4, 400)
        enemy_cell = obs[:, 1].reshape(4, -1).argmax(axis=1)  # the first enemy cell, row-major
        score = 0.0
        for t in range(24):
            obs, _, term, trunc, info = env.step(enemy_cell if first_click and t == 0 else noop)
            score += float(info["score"].sum())
        return score

    assert run(first_click=True) >= 20 and run(first_click=False) == 0


def test_observation_batch_equals_one_screen_at_a_time():
    screens = _stepped_world()._screens
    parts = [UnitLayer(20, 20), UnitChannels(32, 32), Egocentric(), ObjectiveChannels("beacon"),
             ObjectiveChannels("enemies", hp_levels=4), ObjectiveChannels("shards", 64, 64),
             ObjectiveMap(hp_levels=4)]
    for part in parts:
        part.bind(ScreenGeometry(64))
        want = np.stack([part({"feature_screen": s}) for s in screens])
        got = part.batch(screens)
        assert got.dtype == np.uint8 and np.array_equal(got, want), type(part).__name__


class _ScoreWithScenes(Sparse):
    uses_scene = True  # forces the env to locate army and target every step


def test_scenes_are_located_only_when_read_and_termination_does_not_depend_on_them():
    lazy = BatchedMinigameEnv("DefeatRoaches", 4, action_space=GridActions(8, 8, "Attack_screen"), seed=2)
    eager = BatchedMinigameEnv("DefeatRoaches", 4, action_space=GridActions(8, 8, "Attack_screen"),
                               reward=_ScoreWithScenes(), seed=2)
    lazy.reset(seed=2)
    eager.reset(seed=2)
    rng = np.random.default_rng(2)
    ended = 0
    for _ in range(200):
        act = rng.integers(64, size=4)
        a, b = lazy.step(act), eager.step(act)
        for x, y in zip(a[:4], b[:4]):
            assert np.array_equal(x, y)
        dead = np.array([s["army_xy"] is None for s in eager._scenes])
        assert np.array_equal(b[2], (b[2] | b[3]) & dead)  # terminated: the episode ended with no army
        ended += int(b[2].sum())
        done = b[2] | b[3]
        if done.any():
            lazy.reset(options={"reset_mask": done})
            eager.reset(options={"reset_mask": done})
    assert ended > 0  # random attacks lose the marines now and then
    assert all(s["army_xy"] is None for s in lazy._scenes)  # grid + sparse never looked


def test_resize_max_equals_a_block_maximum_by_reduceat():
    rng = np.random.default_rng(0)
    for h, w, height, width in ((42, 58, 20, 20), (42, 58, 64, 64), (42, 58, 17, 33), (5, 7, 5, 3), (9, 4, 1, 1)):
        a = rng.integers(0, 5, size=(3, 2, h, w)).astype(np.uint8)
        rows, cols = (np.arange(height) * h) // height, (np.arange(width) * w) // width
        want = np.maximum.reduceat(a, rows, axis=-2) if height < h else a[..., rows, :]
        want = np.maximum.reduceat(want, cols, axis=-1) if width < w else want[..., cols]
        assert np.array_equal(resize_max(a, height, width), want), (h, w, height, width)


def test_target_actions_and_info_screens_on_the_batched_core():
    """TargetActions (Move_screen and Attack_screen at any pixel, the HDRLN's env actions): each
    index becomes its own function's core command; with info_screen the infos carry every world's
    raw screen and army position, as the façades' infos do."""
    from sc2hrl.engine import core
    from sc2hrl.envs.observations import army_position
    from sc2hrl.envs.target_actions import TargetActions

    env = BatchedMinigameEnv("DefeatRoaches", 3, action_space=TargetActions(), seed=4, info_screen=True)
    ref = BatchedMinigameEnv("DefeatRoaches", 3, action_space=TargetActions(), seed=4)
    _, info = env.reset(seed=4)
    ref.reset(seed=4)
    assert info["screen"].shape == (3, len(SCREEN_NAMES), 64, 64)
    rng = np.random.default_rng(4)
    pixels = env.actions.pixels
    for _ in range(12):
        act = rng.integers(env.actions.n, size=3)
        commands = np.zeros((3, 3), np.int64)
        for w, a in enumerate(act):
            code = core.CMD_ATTACK if a >= pixels else core.CMD_MOVE
            commands[w] = (code, *env.actions.target(int(a), None))
        _, _, _, _, info = env.step(act)
        ref.world.step(commands)
        assert np.array_equal(env.world.pos, ref.world.pos) and np.array_equal(env.world.hp, ref.world.hp)
        assert np.array_equal(info["screen"], env._screens)
        for w in range(3):
            army = army_position(info["screen"][w])
            assert info["army_xy"][w] == (None if army is None else tuple(map(float, army)))
    assert set(BatchedMinigameEnv("DefeatRoaches", 2, seed=0).reset(seed=0)[1]) == {"score"}  # off by default


def test_rollout_vector_counts_one_whole_episode_per_world():
    """rollout_vector: each world's first episode, whatever its length (short DefeatRoaches
    episodes are not over-represented), its return and game score exactly as a plain loop sums them."""
    import torch

    from sc2hrl.agents.greedy import GreedyAgent
    from sc2hrl.loops.rollout import rollout_vector

    def q(x):  # attack the cell under the first enemy pixel row-major, else the middle cell
        flat = (x[:, -1] > 0).flatten(1).float()
        return flat + 1e-3 * torch.arange(flat.shape[1], 0, -1)

    def make_env():
        return BatchedMinigameEnv("DefeatRoaches", 6, action_space=GridActions(20, 20, function="Attack_screen"),
                                  observation=ObjectiveChannels("enemies", 20, 20), seed=1)

    res = rollout_vector(GreedyAgent(q), make_env(), seed=7)
    env, actor = make_env(), GreedyAgent(q)
    obs, _ = env.reset(seed=7)
    live, ret, score, length = np.ones(6, bool), np.zeros(6), np.zeros(6), np.zeros(6, int)
    while live.any():
        obs, r, term, trunc, info = env.step(actor.act_batch(obs))
        ret += np.where(live, r, 0)
        score += np.where(live, info["score"], 0)
        length += live
        live &= ~(term | trunc)
    np.testing.assert_array_equal(res.lengths, length)
    np.testing.assert_allclose(res.returns, ret)
    np.testing.assert_allclose(res.scores, score)
    assert len(res.scores) == 6 and res.lengths.min() >= 1 and len(set(res.lengths.tolist())) > 1


def test_info_scene_gives_the_focus_fire_expert_its_target_on_the_batched_core():
    """Supervised episodes on env.batched=true: with info_scene the expert finds the weakest roach
    (army_xy, target_xy, action_space in each world's info, as on the façade); without, it has no
    goal and clicks the default cell."""
    from sc2hrl.agents.minigame_experts import FocusFireExpert
    from sc2hrl.loops.rollout import split_infos

    def play(scene: bool) -> float:
        env = BatchedMinigameEnv("DefeatRoaches", 16, action_space=GridActions(20, 20, "Attack_screen"),
                                 observation=ObjectiveChannels("enemies", 20, 20), seed=0, info_scene=scene)
        obs, info = env.reset(seed=0)
        if scene:
            assert {"army_xy", "target_xy", "action_space"} <= set(info) and len(info["target_xy"]) == 16
        expert, done, score = FocusFireExpert(), np.zeros(16, bool), np.zeros(16)
        while not done.all():
            infos = [{**i, "action_space": env.actions} for i in split_infos(info, 16)]
            obs, _, term, trunc, info = env.step(np.array([expert(o, i) for o, i in zip(obs, infos)]))
            score += np.where(done, 0, info["score"])
            done |= term | trunc
        return float(score.mean())

    assert play(scene=True) >= play(scene=False) + 5  # 100 episodes: 32.65 against 17.90


def test_supervised_episodes_turn_on_the_batched_infos_the_expert_reads():
    from hydra import compose, initialize_config_dir

    from sc2hrl.agents.minigame_experts import FocusFireExpert
    from sc2hrl.config.store import register_configs
    from sc2hrl.config.validate import validate_train
    from sc2hrl.loops.rollout import split_infos
    from sc2hrl.wiring.agents import build_agent
    from sc2hrl.wiring.envs import build_vector_env
    from tests.conftest import ROOT

    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("train", overrides=["experiment=ablations/dqn_fast_dr", "env.num_envs=2"])
        supervised = compose("train", overrides=["experiment=ablations/dqn_fast_dr", "env.num_envs=2",
                                                 "agent.supervised_episodes=4"])
    assert not build_vector_env(cfg).unwrapped.info_scene
    envs = build_vector_env(supervised)
    assert envs.unwrapped.info_scene
    validate_train(supervised)
    agent = build_agent(supervised, envs, torch.device("cpu"))
    obs, info = envs.reset(seed=0)
    infos = split_infos(info, 2)
    assert agent.supervised and agent.needs_infos
    assert list(agent.act_batch(obs, infos)) == [FocusFireExpert()(o, i) for o, i in zip(obs, infos)]


# the maps whose army starts selected or that have none (elsewhere the façade spends a loop on its first
# select_army, which the batched core's auto-selection does not: the per-map tests pin those down)
PRESELECTED = ("FindAndDefeatZerglings", "DefeatRoaches", "DefeatZerglingsAndBanelings", "CollectMineralsAndGas",
               "BuildMarines")


@pytest.mark.parametrize("map_name", PRESELECTED)
def test_the_facade_and_the_batched_core_play_the_same_episode_on_every_map(map_name):
    """Same seed, same grid actions (Attack_screen clicks, no-ops): the same observations, rewards and
    game loops step for step, on every map (the fog and the moving camera's maps, the economy's). The
    selection channel aside: the batched core selects the army at a reset, the façade at its first click."""
    grid = dict(rows=8, cols=8, function="Attack_screen", noop=True)
    facade = make_minigame(map_name, action_space=GridActions(**grid), observation=UnitChannels(24, 24))
    batched = BatchedMinigameEnv(map_name, 1, action_space=GridActions(**grid), observation=UnitChannels(24, 24),
                                 seed=0)
    rng = np.random.default_rng(3)
    o1, _ = facade.reset(seed=11)
    ob, _ = batched.reset(seed=11)
    keep = [0, 1, 2, 3, 5]  # UnitChannels without "selected"
    for t in range(60):
        assert np.array_equal(o1[keep], ob[0][keep]), t
        a = int(rng.integers(65))
        o1, r1, te1, tr1, i1 = facade.step(a)
        ob, rb, teb, trb, ib = batched.step(np.array([a]))
        assert r1 == pytest.approx(float(rb[0])) and i1["game_loop"] == batched.world.game_loop[0], t
        assert (te1, tr1) == (bool(teb[0]), bool(trb[0]))
        if te1 or tr1:
            break
