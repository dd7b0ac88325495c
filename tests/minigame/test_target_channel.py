"""``env.channels=[target]``: the enemy the last Attack_screen click landed on, followed as it moves."""

import numpy as np
import pytest
from hydra import compose, initialize_config_dir

from sc2hrl.config.errors import ConfigError
from sc2hrl.config.store import register_configs
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.channels import draw_pixel
from sc2hrl.envs.channels import target as tc
from sc2hrl.envs.observations import ScreenGeometry
from sc2hrl.envs.view import see
from sc2hrl.wiring.envs import build_batched_env, build_env, build_vector_env
from sc2hrl.wiring.skills import minigame_parts
from tests.conftest import ROOT

register_configs()
KITE_BASE = ["experiment=ablations/dqn_fast_dr", "reward=combat", "env.step_mul=2", "action_space.noop=true",
             "action_space.retreat=true", "env.use_feature_units=true"]
KITE = [*KITE_BASE, "env.channels=[target]"]


def tags(env):
    """The tracked tag of each world, from the view's target channel."""
    return next(c for c in env.channels if isinstance(c, tc.TargetChannel)).tags


def compose_train(*overrides):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose("train", overrides=list(overrides))


def kite_grid():
    return GridActions(20, 20, "Attack_screen", noop=True, retreat=True).bind(ScreenGeometry(64))


def roaches(env, w):
    """(tag, x, y) of world w's living roaches, from the feature units the channel reads."""
    enemies = tc.Enemies(env.unwrapped.feature_units(w))
    return [(int(t), x, y) for t, (x, y, _) in zip(enemies.tags, enemies.xyr)]


def test_a_click_on_a_roach_tracks_it_a_click_on_ground_clears_it_other_actions_keep_it():
    grid = kite_grid()
    env = see(BatchedMinigameEnv("DefeatRoaches", 2, seed=3, step_mul=2, action_space=grid), ["target"])
    obs, _ = env.reset(seed=3)
    assert obs.shape == (2, 2, 64, 64) and not obs[:, -1].any()  # nothing attacked yet
    tag, x, y = roaches(env, 0)[1]
    on_roach = grid.action_for(None, (x + 0.5, y + 0.5))
    acts = np.array([on_roach, grid.retreat_index])
    obs, *_ = env.step(acts)
    assert tags(env)[0] == tag and tags(env)[1] == tc.NONE  # world 1 only stepped back: nothing tracked
    followed = 0
    for _ in range(25):  # the squad fights it, the roaches walk towards the marines
        obs, *_ = env.step(np.array([400, 400]))  # no-ops keep the order and the tracked roach
        now = {int(t): (px, py) for t, px, py in roaches(env, 0)}
        if tag not in now:
            break
        assert tags(env)[0] == tag
        expected = draw_pixel(env.unwrapped.observation, now[tag])
        assert np.array_equal(obs[0, -1], expected)  # where it stands now
        followed += 1
    assert followed >= 5
    moved = now.get(tag)
    obs, *_ = env.step(np.array([grid.retreat_index, 400]))  # a Move keeps it
    assert tags(env)[0] == (tag if moved is not None else tc.NONE)
    obs, *_ = env.step(np.array([0, 0]))  # the top-left cell: empty ground, an attack-move
    assert (tags(env) == tc.NONE).all() and not obs[:, -1].any()


def test_the_mark_goes_with_its_roach_s_death_and_with_a_reset_of_its_world_only():
    grid = kite_grid()
    env = see(BatchedMinigameEnv("DefeatRoaches", 2, seed=4, step_mul=2, action_space=grid), ["target"])
    env.reset(seed=4)
    picks = [roaches(env, w)[0] for w in range(2)]
    env.step(np.array([grid.action_for(None, (x + 0.5, y + 0.5)) for _, x, y in picks]))
    assert [int(t) for t in tags(env)] == [int(p[0]) for p in picks]
    obs, _ = env.reset(options={"reset_mask": np.array([True, False])})
    assert tags(env)[0] == tc.NONE and tags(env)[1] == picks[1][0]
    assert not obs[0, -1].any() and obs[1, -1].any()
    world = env.unwrapped.world  # kill the tracked roach of world 1: the mark goes
    slot = np.flatnonzero(world.tag[1] == picks[1][0])[0]
    world.hp[1, slot] = 0.0
    obs, *_ = env.step(np.array([400, 400]))
    assert tags(env)[1] == tc.NONE and not obs[1, -1].any()


def test_one_env_tracks_from_feature_units_as_the_batched_core_does():
    cfg = compose_train(*KITE)
    env = build_env(cfg)
    obs, info = env.reset(seed=0)
    assert obs.shape[0] == env.observation_space.shape[0] and not obs[-1].any()
    grid = env.unwrapped.actions
    enemies = tc.Enemies(env.unwrapped.feature_units())
    tag, (x, y, _) = enemies.tags[0], enemies.xyr[0]
    obs, *_ = env.step(int(grid.action_for(None, (x + 0.5, y + 0.5))))
    assert tags(env)[0] == tag and obs[-1].any()
    now = tc.Enemies(env.unwrapped.feature_units())
    assert np.array_equal(obs[-1], draw_pixel(env.unwrapped.observation, now.xyr[now.tags == tag][0, :2]))
    with pytest.raises(ValueError, match="use_feature_units"):
        build_env(compose_train(*KITE, "env.use_feature_units=false")).reset(seed=0)


def test_the_channel_needs_attack_clicks_and_skills_refuse_it():
    with pytest.raises(ValueError, match="Attack_screen"):
        tc.TargetChannel(BatchedMinigameEnv("DefeatRoaches", 1, seed=0, action_space=GridActions(20, 20).bind(
            ScreenGeometry(64))), 1)
    cfg = compose_train(*KITE, "env.num_envs=2", "replay.capacity=1000")
    envs = build_vector_env(cfg)
    obs, _ = envs.reset(seed=0)
    assert obs.shape == (2, 3, 20, 20)  # the enemies' and own channels, the target
    with pytest.raises(ConfigError, match="'target'"):
        minigame_parts(cfg)
    with pytest.raises(ValueError, match="per_unit"):
        build_env(compose_train("experiment=ablations/dqn_fast_cms", "action_space.per_unit=true",
                                "env.channels=[target]", "action_space.function=Attack_screen"))


def test_one_env_and_the_batched_core_see_the_same_kiting_episode_for_the_same_seed():
    """A world of the batched core reset with seed s is the façade's episode of seed s, channels included."""
    cfg = compose_train(*KITE_BASE, "env.channels=[order,weapon,target]", "env.observation.hp_levels=4")
    one, batched = build_env(cfg), build_batched_env(cfg, 1)
    rng = np.random.default_rng(0)
    o1, _ = one.reset(seed=20003)
    ob, _ = batched.reset(seed=20003)
    assert np.array_equal(o1, ob[0])
    grid, tracked = one.unwrapped.actions, 0
    for t in range(40):  # clicks on roaches, on the ground, retreats and no-ops
        enemies = tc.Enemies(one.unwrapped.feature_units())
        if t % 4 == 0 and len(enemies):
            a = grid.action_for(None, tuple(enemies.xyr[rng.integers(len(enemies)), :2] + 0.5))
        else:
            a = int(rng.choice([rng.integers(400), 400, grid.retreat_index]))
        o1, r1, te1, tr1, _ = one.step(int(a))
        ob, rb, teb, trb, _ = batched.step(np.array([a]))
        assert np.array_equal(o1, ob[0]) and r1 == pytest.approx(float(rb[0])), t
        tracked += bool(o1[-1].any())
        if te1 or tr1:
            break
    assert tracked >= 5  # the target channel was on in some of the compared steps
