"""Reward formulas on hand-made positions; network shapes."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from sc2hrl.envs.rewards import Combat, Diff, Distance, Sparse
from sc2hrl.networks.fully_conv import FullyConv
from sc2hrl.networks.small_conv import SmallConv


def scene(army, target):
    return {"army_xy": army, "target_xy": target}


def test_sparse_is_the_score():
    assert Sparse()(2.0, scene((0, 0), (1, 1)), scene((0, 0), (1, 1)), 10.0) == 2.0


def test_distance_is_score_minus_normalised_distance_after_the_step():
    r = Distance(weight=1.0)(1.0, scene((9, 9), (0, 0)), scene((0, 0), (3, 4)), 10.0)
    assert r == pytest.approx(1.0 - 5 / 10)
    assert Distance(weight=2.0)(0.0, scene(None, None), scene((0, 0), (3, 4)), 10.0) == pytest.approx(-1.0)
    assert Distance()(1.0, scene(None, None), scene(None, (3, 4)), 10.0) == 1.0  # no army: no shaping


def test_diff_is_distance_travelled_towards_the_current_target():
    # moved from (0, 0) to (0, 3) towards (0, 10): 10 -> 7 pixels
    assert Diff()(0.0, scene((0, 0), (0, 10)), scene((0, 3), (0, 10)), 10.0) == pytest.approx(0.3)
    assert Diff(weight=2.0)(0.0, scene((0, 3), (0, 10)), scene((0, 0), (0, 10)), 10.0) == pytest.approx(-0.6)
    # the beacon respawned: both distances are to the new target, so no jump
    r = Diff()(1.0, scene((5, 5), (5, 6)), scene((5, 6), (40, 6)), 10.0)
    assert r == pytest.approx(1.0 + (35.014 - 35.0) / 10, abs=1e-3)
    assert Diff()(1.0, scene(None, None), scene((5, 6), None), 10.0) == 1.0


@pytest.mark.parametrize("in_shape,grid,n", [((1, 64, 84), None, 64 * 84), ((1, 64, 64), (20, 20), 400),
                                             ((6, 64, 64), (42, 58), 42 * 58)])
def test_fully_conv_gives_one_q_value_per_cell(in_shape, grid, n):
    net = FullyConv(in_shape, n, grid=grid)
    assert net(torch.zeros(3, *in_shape)).shape == (3, n)


def test_fully_conv_q_index_is_row_major_over_the_grid():
    net = FullyConv((1, 4, 6), 24, channels=(), kernels=())
    with torch.no_grad():
        net.q.weight.fill_(1.0)
        net.q.bias.zero_()
    x = torch.zeros(1, 1, 4, 6)
    x[0, 0, 2, 5] = 1.0  # row 2, column 5
    assert int(net(x).argmax()) == 2 * 6 + 5


def test_fully_conv_dueling_head_is_value_plus_centred_advantage():
    torch.manual_seed(0)
    net = FullyConv((2, 6, 6), 9, grid=(3, 3), channels=(4,), kernels=(3,), dueling=True)
    x = torch.rand(5, 2, 6, 6)
    q = net(x)
    features = net.features(x)
    value = net.value(features.mean(dim=(2, 3))).squeeze(1)
    advantage = torch.nn.functional.adaptive_avg_pool2d(net.q(features), (3, 3)).flatten(1)
    assert torch.allclose(q.mean(dim=1), value, atol=1e-6)  # the centred advantages average to 0
    assert torch.allclose(q, value[:, None] + advantage - advantage.mean(dim=1, keepdim=True), atol=1e-6)
    q.sum().backward()
    assert net.value.weight.grad.abs().sum() > 0
    assert FullyConv((2, 6, 6), 9, grid=(3, 3)).value is None  # off by default


def test_fully_conv_extra_actions_follow_the_map():
    """extra_actions (a grid's no-op): Q values from the pooled features, after the cells'."""
    torch.manual_seed(0)
    net = FullyConv((2, 6, 6), 10, grid=(3, 3), channels=(4,), kernels=(3,), extra_actions=1)
    x = torch.rand(5, 2, 6, 6)
    q = net(x)
    features = net.features(x)
    assert q.shape == (5, 10)
    assert torch.allclose(q[:, :9], torch.nn.functional.adaptive_avg_pool2d(net.q(features), (3, 3)).flatten(1))
    assert torch.allclose(q[:, 9:], net.extra(features.mean(dim=(2, 3))))
    dueling = FullyConv((2, 6, 6), 10, grid=(3, 3), channels=(4,), kernels=(3,), extra_actions=1, dueling=True)
    assert dueling(x).shape == (5, 10)
    with pytest.raises(ValueError, match="extra actions"):
        FullyConv((2, 6, 6), 9, grid=(3, 3), extra_actions=1)


def test_fully_conv_rejects_a_wrong_grid():
    with pytest.raises(ValueError, match="network.grid"):
        FullyConv((1, 64, 64), 400)


def test_small_conv_shapes():
    assert SmallConv((1, 64, 64), 4)(torch.zeros(2, 1, 64, 64)).shape == (2, 4)
    with pytest.raises(ValueError, match="too small"):
        SmallConv((1, 4, 4), 4)


def test_diff_at_the_reports_scale_pays_about_one_per_step_straight_at_the_beacon():
    assert Diff(normaliser=3.0)(0.0, scene((0, 0), (0, 10)), scene((0, 3), (0, 10)), 71.6) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="normaliser"):
        Diff(normaliser=0.0)
    from sc2hrl.envs.action_spaces import CompassActions
    from sc2hrl.envs.batched import BatchedMinigameEnv

    env = BatchedMinigameEnv("MoveToBeacon", 8, action_space=CompassActions(8.0, directions=8),
                             reward=Diff(normaliser=3.0), target="centroid_neutral", seed=4)
    env.reset(seed=4)
    paid = []
    for _ in range(2):
        scenes = env._scenes
        far = [math.dist(s["army_xy"], s["target_xy"]) > 12 for s in scenes]
        acts = [env.actions.action_for(s["army_xy"], s["target_xy"]) for s in scenes]
        rewards = env.step(np.array(acts))[1]
        paid += [r for r, f in zip(rewards, far) if f]
    assert len(paid) > 4 and 0.8 < np.mean(paid) <= 1.05  # 8 directions: within 22.5 degrees of straight


def test_combat_pays_damage_dealt_and_charges_damage_taken():
    def at(dealt, taken):
        return {"army_xy": None, "target_xy": None, "damage": (dealt, taken)}

    combat = Combat()
    assert combat(0.0, at(0, 0), at(145, 45), 71.6) == pytest.approx(10.0 - 1.0)  # a roach's HP, a marine's
    assert combat(10.0, at(100, 20), at(110, 36), 71.6) == pytest.approx(10 + 10 * 10 / 145 - 16 / 45)
    assert Combat(dealt=1.0, taken=0.0)(-1.0, at(0, 0), at(5, 45), 71.6) == pytest.approx(4.0)
    assert combat(2.0, {"army_xy": None, "target_xy": None, "damage": None}, at(5, 5), 71.6) == 2.0  # unknown
    with pytest.raises(ValueError, match="dealt"):
        Combat(dealt=-1.0)


def test_combat_reward_reads_the_engines_damage_on_the_facade_and_the_batched_core():
    """Both envs pay score + dealt * dD - taken * dT with the damage the engine counted (the
    façade through pysc2's score_by_vital); on DefeatRoaches the squad soon fights."""
    from sc2hrl.envs.action_spaces import GridActions
    from sc2hrl.envs.batched import BatchedMinigameEnv
    from sc2hrl.envs.minigame import make_minigame

    facade = make_minigame("DefeatRoaches", action_space=GridActions(20, 20, function="Attack_screen"),
                           reward=Combat())
    obs, info = facade.reset(seed=3)
    seen = prev = 0.0, 0.0
    fought = False
    for _ in range(30):
        goal = info["target_xy"] or info["army_xy"]
        obs, reward, terminated, truncated, info = facade.step(facade.actions.action_for(info["army_xy"], goal))
        vital = facade._timestep.observation["score_by_vital"]
        seen = (float(vital[0][0]), float(vital[1][0]))
        assert reward == pytest.approx(info["score"] + (seen[0] - prev[0]) * 10 / 145 - (seen[1] - prev[1]) / 45)
        fought |= seen[0] > prev[0]
        prev = seen
        if terminated or truncated:
            break
    assert fought and seen[0] > 0

    env = BatchedMinigameEnv("DefeatRoaches", 4, action_space=GridActions(20, 20, function="Attack_screen"),
                             reward=Combat(), target="weakest_enemy", seed=5)
    env.reset(seed=5)
    for _ in range(20):
        before = env.world.damage.copy()
        acts = [env.actions.action_for(s["army_xy"], (32.0, 30.0)) for s in env._scenes]
        _, rewards, terminated, truncated, info = env.step(np.array(acts))
        live = ~(terminated | truncated)  # ended worlds were reset (their counters restart)
        shaped = info["score"] + (env.world.damage[:, 0] - before[:, 0]) * 10 / 145 \
            - (env.world.damage[:, 1] - before[:, 1]) / 45
        np.testing.assert_allclose(rewards[live], shaped[live], rtol=1e-5, atol=1e-5)
    assert env.world.damage.sum() > 0
