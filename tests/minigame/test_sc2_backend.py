"""The real-SC2 path on pysc2's mock SC2TestEnv, a tiny fake for termination, and the missing-game error."""

from __future__ import annotations  # noqa: I001 - sc2hrl (the pysc2 workarounds) goes before pysc2

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sc2hrl  # noqa: F401
from pysc2.env import environment, mock_sc2_env

from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.minigame import MinigameEnv, make_minigame
from sc2hrl.envs.sc2_backend import SC2NotFoundError, check_game, sc2

MOCK = "pysc2.env.mock_sc2_env.SC2TestEnv"


@pytest.mark.sc2
def test_sc2_backend_builds_pysc2_envs_with_the_settings():
    seen = {}

    class Recording(mock_sc2_env.SC2TestEnv):
        def __init__(self, **kwargs):
            seen.update(kwargs)
            super().__init__(**kwargs)

    env = sc2("MoveToBeacon", screen_size=32, minimap_size=24, step_mul=16, game_steps_per_episode=480,
              env_class=Recording)(7)
    assert seen["map_name"] == "MoveToBeacon" and seen["step_mul"] == 16 and seen["random_seed"] == 7
    assert seen["game_steps_per_episode"] == 480
    dims = seen["agent_interface_format"].feature_dimensions
    assert (dims.screen.x, dims.minimap.x) == (32, 24)
    assert env.observation_spec()[0]["feature_screen"] == (27, 32, 32)


@pytest.mark.sc2
def test_minigame_env_on_the_mock_sc2_env():
    env = make_minigame("MoveToBeacon", backend="sc2", sc2_env_class=MOCK, action_space=GridActions(20, 20))
    check_env(env, skip_render_check=True)
    obs, info = env.reset(seed=0)
    assert obs.shape == (1, 64, 64) and info["army_xy"] is None  # the mock shows no units
    for _ in range(20):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert reward == 0.0 and info["score"] == 0.0
        if terminated or truncated:
            break
    assert truncated and not terminated  # the mock's 10-step episode: out of time, nobody died


@pytest.mark.sc2
def test_the_sc2_backend_is_not_relaunched_per_seed():
    env = make_minigame("MoveToBeacon", backend="sc2", sc2_env_class=MOCK)
    env.reset(seed=0)
    first = env.sc2_env
    env.reset(seed=1)
    assert env.sc2_env is first


def test_missing_game_is_one_clear_line(monkeypatch, tmp_path):
    monkeypatch.setenv("SC2PATH", str(tmp_path / "nowhere"))
    with pytest.raises(SC2NotFoundError) as err:
        make_minigame("MoveToBeacon", backend="sc2")
    msg = str(err.value)
    assert "\n" not in msg and "SC2PATH" in msg and "env.backend=embedded" in msg and "nowhere" in msg
    assert isinstance(err.value, FileNotFoundError)  # train.py prints it as one `error:` line


def test_missing_map_is_one_clear_line(monkeypatch, tmp_path):
    (tmp_path / "Versions" / "Base75689").mkdir(parents=True)
    monkeypatch.setenv("SC2PATH", str(tmp_path))
    with pytest.raises(SC2NotFoundError, match="MoveToBeacon.SC2Map is missing"):
        check_game("MoveToBeacon")
    with pytest.raises(SC2NotFoundError, match="only in the embedded engine"):
        check_game("ComplexDomain")


class FakeSC2Env:
    """A pysc2-style env of scripted timesteps: units appear, then all die (LAST)."""

    def __init__(self, frames):
        self.frames, self.i, self.calls = frames, 0, []

    def observation_spec(self):
        return ({"feature_screen": (27, 16, 16)},)

    def _ts(self):
        step_type, units = self.frames[self.i]
        screen = np.zeros((27, 16, 16), np.int32)
        for x, y in units:
            screen[5, y, x] = 1
        obs = {"feature_screen": screen, "available_actions": np.array([0, 7, 12, 331]), "game_loop": [self.i]}
        return (environment.TimeStep(step_type, -1.0 if step_type == environment.StepType.LAST else 0.0, 1.0, obs),)

    def reset(self):
        self.i = 0
        return self._ts()

    def step(self, actions, step_mul=None):
        self.calls.append(actions[0].function)
        self.i += 1
        return self._ts()

    def close(self):
        pass


def test_all_units_dead_terminates():
    S = environment.StepType
    env = MinigameEnv(FakeSC2Env([(S.FIRST, [(5, 5)]), (S.MID, [(6, 5)]), (S.LAST, [])]), screen_size=16)
    env.reset()
    assert env.step(1)[2:4] == (False, False)
    _, reward, terminated, truncated, info = env.step(1)
    assert terminated and not truncated and reward == -1.0 and info["score"] == -1.0
    assert env.sc2_env.calls == [331, 331]  # Move_screen available: no selection needed


def test_no_army_on_screen_is_a_no_op():
    S = environment.StepType
    env = MinigameEnv(FakeSC2Env([(S.FIRST, []), (S.LAST, [])]), screen_size=16)
    env.reset()
    *_, truncated, info = env.step(0)
    assert truncated and env.sc2_env.calls == [0] and info["target_pixel"] is None


@pytest.mark.sc2
@pytest.mark.parametrize("map_name", ["FindAndDefeatZerglings", "DefeatZerglingsAndBanelings",
                                      "CollectMineralsAndGas", "BuildMarines"])
def test_the_newer_minigames_are_pysc2_maps_of_the_same_name(map_name):
    from pysc2 import maps

    assert maps.get(map_name).filename == map_name  # the real game's map behind env.backend=sc2
    seen = {}

    class Recording(mock_sc2_env.SC2TestEnv):
        def __init__(self, **kwargs):
            seen.update(kwargs)
            super().__init__(**kwargs)

    sc2(map_name, env_class=Recording)(0)
    assert seen["map_name"] == map_name


@pytest.mark.sc2
def test_the_generic_agents_env_on_the_mock_sc2_env():
    from sc2hrl.envs.options import pysc2

    env = pysc2(make_minigame("BuildMarines", backend="sc2", sc2_env_class=MOCK))
    obs, _ = env.reset(seed=0)
    assert obs.shape == env.interface.shape
    obs, reward, *_ = env.step(env.action_space.sample())
    assert obs.shape == env.interface.shape and reward == 0.0
