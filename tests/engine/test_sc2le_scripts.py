"""The scripted agents of the four newer SC2LE maps (``sc2hrl.agents.sc2le_scripts``): pysc2 agents that
play their map through pysc2's own calls on the embedded engine, far above a random agent (the
fidelity benchmark's rows: random 3.8 / 23.1 / 67.8 / 0.0, scripts 48.2 / 298.0 / 4632.4 / 114.0 over 100
episodes)."""

import contextlib
import io

import pytest
from pysc2.agents import base_agent
from pysc2.env import run_loop

from sc2hrl.agents import sc2le_scripts
from sc2hrl.engine import make_env


class Scores(base_agent.BaseAgent):
    """Records each episode's score of the agent it wraps."""

    def __init__(self, inner):
        super().__init__()
        self.inner, self.scores = inner, []

    def setup(self, obs_spec, action_spec):
        super().setup(obs_spec, action_spec)
        self.inner.setup(obs_spec, action_spec)

    def reset(self):
        super().reset()
        self.inner.reset()
        self.scores.append(0.0)

    def step(self, obs):
        self.scores[-1] += obs.reward
        return self.inner.step(obs)


@pytest.mark.parametrize("map_name, floor", [("FindAndDefeatZerglings", 20), ("DefeatZerglingsAndBanelings", 100),
                                             ("CollectMineralsAndGas", 4000), ("BuildMarines", 90)])
def test_each_script_plays_its_map_far_above_random(map_name, floor):
    env = make_env(map_name, random_seed=3, use_feature_units=True)
    agent = Scores(sc2le_scripts.SCRIPTS[map_name]())
    with contextlib.redirect_stdout(io.StringIO()):  # run_loop prints its fps
        run_loop.run_loop([agent], env, max_episodes=1)
    assert agent.scores[0] >= floor, agent.scores
