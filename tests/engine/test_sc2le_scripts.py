"""The scripted agents of the four newer SC2LE maps (``sc2hrl.agents.sc2le_scripts``): pysc2 agents that
play their map through pysc2's own calls on the embedded engine, far above a random agent (the
fidelity benchmark's rows: random 3.8 / 23.1 / 67.8 / 0.0, scripts 48.2 / 298.0 / 4632.4 / 114.0 over 100
episodes)."""

import contextlib
import io

import pytest
from pysc2.env import run_loop

from sc2hrl.agents import sc2le_scripts
from sc2hrl.engine import make_env
from sc2hrl.loops.pysc2_agent import EpisodeScores


@pytest.mark.parametrize("map_name, floor", [("FindAndDefeatZerglings", 20), ("DefeatZerglingsAndBanelings", 100),
                                             ("CollectMineralsAndGas", 4000), ("BuildMarines", 90)])
def test_each_script_plays_its_map_far_above_random(map_name, floor):
    env = make_env(map_name, random_seed=3, use_feature_units=True)
    agent = EpisodeScores(sc2le_scripts.SCRIPTS[map_name]())
    with contextlib.redirect_stdout(io.StringIO()):  # run_loop prints its fps
        run_loop.run_loop([agent], env, max_episodes=1)
    assert agent.scores[0] >= floor, agent.scores
