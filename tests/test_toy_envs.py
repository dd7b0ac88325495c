import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sc2hrl.envs  # noqa: F401 - registers ids
from sc2hrl.agents.experts import AcrobotExpert, CartPoleExpert, PendulumExpert
from sc2hrl.envs import TOY_IDS
from sc2hrl.wiring.envs import make_env


@pytest.mark.filterwarnings("ignore:.*Box observation space (minimum|maximum) value is:UserWarning")
@pytest.mark.parametrize("env_id", sorted(TOY_IDS))
def test_check_env_and_limits(env_id):  # CartPole's unbounded velocities are gymnasium's own
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.spec.max_episode_steps == 1500
    values = env.unwrapped.action_values
    assert env.action_space.n == len(values)
    assert min(values) == -1.0 and max(values) == 1.0 and 0.0 in values


def test_cartpole_noop_and_reward():
    env = gym.make("sc2hrl/ToyCartPole-v0")
    env.reset(seed=0)
    env.unwrapped.state = np.zeros(4)
    obs, r, term, trunc, _ = env.step(1)  # no-op from rest stays at rest
    assert r == 1.0 and not term
    np.testing.assert_allclose(obs, 0.0, atol=1e-7)
    _, _, _, _, _ = env.step(2)
    assert env.unwrapped.state[1] > 0  # push right accelerates the cart right


def test_pendulum_down_start_and_upright_reward():
    env = gym.make("sc2hrl/ToyPendulum-v0")
    obs, _ = env.reset(seed=0, options={"start": "down"})
    np.testing.assert_allclose(obs, [-1.0, 0.0, 0.0], atol=1e-6)
    _, r, *_ = env.step(1)
    assert r == 0.0  # hanging down is not upright
    env.unwrapped.state = np.array([0.0, 0.0])
    _, r, *_ = env.step(1)
    assert r == 1.0
    with pytest.raises(ValueError, match="start"):
        env.reset(options={"start": "sideways"})


def test_acrobot_reward_is_zero_only_when_terminal():
    env = gym.make("sc2hrl/ToyAcrobot-v0")
    env.reset(seed=0)
    _, r, term, _, _ = env.step(1)
    assert (r, term) == (-1.0, False)


@pytest.mark.parametrize("env_id,expert,opts,minimum", [
    ("sc2hrl/ToyCartPole-v0", CartPoleExpert, None, 1500),
    ("sc2hrl/ToyAcrobot-v0", AcrobotExpert, None, -400),
    ("sc2hrl/ToyPendulum5-v0", PendulumExpert, {"start": "down"}, 1000),
])
def test_experts_solve_their_problem(env_id, expert, opts, minimum):
    env = gym.make(env_id)
    policy = expert(env.unwrapped.action_values)
    obs, _ = env.reset(seed=3, options=opts)
    total, done = 0.0, False
    while not done:
        obs, r, term, trunc, _ = env.step(policy(obs))
        total, done = total + r, term or trunc
    assert total >= minimum


def test_make_env_unknown_id():
    with pytest.raises(ValueError, match="env.id: unknown gymnasium id"):
        make_env("sc2hrl/NoSuchThing-v0")
