"""A trained minigame run plays through pysc2's own run_loop as a pysc2 agent."""

import pytest

from sc2hrl import pysc2_compat  # noqa: F401
from tests.conftest import TINY, run_entry


@pytest.mark.sc2
def test_trained_run_plays_through_pysc2_run_loop(tmp_path):
    from pysc2.env import run_loop

    from sc2hrl.engine import make_env
    from sc2hrl.loops.pysc2_agent import TrainedAgent

    run = tmp_path / "run"
    run_entry("train.py", "agent=compass", "env=move2beacon", *TINY, "train.episodes=2",
              f"hydra.run.dir={run}")
    agent = TrainedAgent(run, checkpoint="latest")
    calls = []
    step = agent.step

    def recording_step(obs):
        call = step(obs)
        calls.append(int(call.function))
        return call

    agent.step = recording_step
    env = make_env("MoveToBeacon", random_seed=1, game_steps_per_episode=400)
    run_loop.run_loop([agent], env, max_episodes=1)  # the engine raises on any invalid call
    env.close()
    assert agent.episodes == 1 and agent.steps == len(calls) >= 40
    assert calls[0] == 7 and set(calls[1:]) <= {331, 7, 0}  # select the army, then Move_screen
    assert calls.count(331) > 0.8 * len(calls)


def test_toy_run_is_refused(tiny_run):
    from sc2hrl.loops.pysc2_agent import TrainedAgent

    with pytest.raises(ValueError, match="not a minigame run"):
        TrainedAgent(tiny_run)


def test_evaluate_saves_gifs_of_a_minigame_run(tmp_path):
    from PIL import Image

    run = tmp_path / "run"
    run_entry("train.py", "agent=compass", "env=move2beacon", *TINY, "train.episodes=2",
              "env.game_steps_per_episode=160", f"hydra.run.dir={run}")
    run_entry("evaluate.py", f"run={run}", "episodes=2", "gif=1", f"hydra.run.dir={tmp_path / 'e'}")
    gif = Image.open(run / "results" / "episode_000.gif")
    assert gif.n_frames == 21 and gif.size[0] >= 64  # reset frame + 160 loops / step_mul 8
