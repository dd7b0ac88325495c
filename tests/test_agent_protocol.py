"""Every agent option satisfies the agent protocol and runs train -> evaluate (GIF included) ->
``TrainedAgent`` through pysc2's own ``run_loop``, in process; acting never touches a replay."""


import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from sc2hrl.agents.base import Actor, Agent, AgentSpec, epsilon_greedy
from sc2hrl.config.errors import ConfigError
from sc2hrl.config.store import register_configs
from sc2hrl.loops.evaluation import evaluate_run
from sc2hrl.loops.rollout import rollout
from sc2hrl.loops.train import Trainer
from sc2hrl.wiring.agents import build_agent
from sc2hrl.wiring.envs import build_env, build_vector_env
from tests.conftest import ROOT

CONF = ROOT / "conf"
register_configs()

# each agent option on a minigame it can play (the pysc2 adapter needs one); tiny episodes
SETUPS = {
    "dqn": ["env=move2beacon", "action_space=compass", "reward=diff", "network=small_conv"],
    "compass": ["env=move2beacon"],
    "report_compass": ["env=move2beacon"],
    "grid": ["env=move2beacon", "action_space=grid20", "network.grid=[20,20]", "env.observation.height=20",
             "env.observation.width=20"],
    "hdrln": ["env=complex_domain", "agent.skills.kind=scripted", "env.observation.height=32",
              "env.observation.width=32"],
    "ppo": ["env=move2beacon", "action_space=grid20", "network.kind=fully_conv", "network.grid=[20,20]",
            "env.observation.height=20", "env.observation.width=20", "agent.rollout_steps=16"],
    "a2c": ["env=move2beacon", "action_space=grid20", "network.kind=fully_conv", "network.grid=[20,20]",
            "env.observation.height=20", "env.observation.width=20"],
    # a toy-problem agent: trained and evaluated here; it cannot play a minigame through pysc2
    "hdrln_toy": ["env=cartpole", "agent.skills.kind=none", "env.max_episode_steps=80"],
}
TOY = {"hdrln_toy"}
COMMON = ["train.episodes=2", "env.game_steps_per_episode=160", "train.model_save_period=1", "train.progress=false",
          "eval.every_episodes=0"]
DQN_TINY = ["agent.learning_starts=10", "agent.batch_size=8", "replay.capacity=400", "agent.train_frequency=1"]


def tiny(option: str) -> list[str]:
    common = [o for o in COMMON if not o.startswith("env.")] if option in TOY else COMMON
    return common + ([] if option in ("ppo", "a2c") else DQN_TINY)  # actor-critics: no replay


def compose_cfg(config: str, overrides) -> OmegaConf:
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose(config, overrides=list(overrides))


def updates_of(agent) -> int:
    inner = getattr(agent, "controller", agent)
    return inner.policy.updates if hasattr(inner, "policy") else inner.updates


def test_every_agent_option_has_a_setup_here():
    assert set(SETUPS) == {p.stem for p in (CONF / "agent").glob("*.yaml")}


@pytest.mark.sc2
@pytest.mark.parametrize("option", sorted(SETUPS))
def test_agent_option_trains_evaluates_with_gif_and_plays_through_pysc2(option, tmp_path):
    from PIL import Image
    from pysc2.env import run_loop

    from sc2hrl.engine import make_env
    from sc2hrl.loops.pysc2_agent import TrainedAgent

    cfg = compose_cfg("train", [f"agent={option}", *SETUPS[option], *tiny(option)])
    run = tmp_path / "run"
    (run / ".hydra").mkdir(parents=True)
    OmegaConf.save(cfg, run / ".hydra" / "config.yaml")
    env = build_vector_env(cfg)
    agent = build_agent(cfg, env, torch.device("cpu"))
    assert isinstance(agent, Agent) and isinstance(agent, Actor)
    Trainer(agent, env, lambda: build_env(cfg), cfg, run).run()
    assert agent.episodes == 2 and updates_of(agent) > 0 and (run / "checkpoints" / "latest.pt").is_file()

    gif = 0 if option in TOY else 1
    eval_cfg = compose_cfg("evaluate", [f"run={run}", "episodes=2", "num_envs=2", f"gif={gif}", "progress=false"])
    summaries = evaluate_run(run, cfg, eval_cfg, tmp_path / "eval")
    assert summaries[0]["train_step"] == agent.steps
    if option in TOY:
        return
    gif = Image.open(run / "results" / "episode_000.gif")
    assert gif.n_frames > 2

    player = TrainedAgent(run)
    assert isinstance(player.actor, Actor)
    sc2 = make_env(str(cfg.env.map_name), screen_size=int(cfg.env.screen_size), random_seed=3,
                   game_steps_per_episode=160)
    run_loop.run_loop([player], sc2, max_episodes=1)  # the engine raises on any invalid call
    sc2.close()
    assert player.episodes == 1 and player.steps >= 20


@pytest.mark.parametrize("option", ["dqn", "hdrln"])
def test_an_acting_only_agent_has_no_replay_and_rollouts_never_update(option):
    cfg = compose_cfg("train", [f"agent={option}", *SETUPS[option], *tiny(option)])
    env = build_env(cfg)
    actor = build_agent(cfg, env, torch.device("cpu"), acting_only=True)
    policy = getattr(actor, "controller", actor).policy
    assert policy.replay is None
    before = [p.detach().clone() for p in policy.network.parameters()]
    res = rollout(actor, lambda: build_env(cfg), episodes=2, num_envs=2, seed=0)
    assert len(res.returns) == 2 and policy.updates == 0
    assert all(torch.equal(a, b) for a, b in zip(before, policy.network.parameters()))
    actor.train()
    obs = np.stack([env.reset(seed=0)[0]])
    with pytest.raises(RuntimeError, match="acting only"):
        actor.observe_batch(obs, np.zeros(1, np.int64), np.zeros(1), obs, np.zeros(1, bool), np.zeros(1, bool))


def test_a_shared_group_an_agent_does_not_take_is_refused(tmp_path):
    """An agent whose from_spec takes no replay: setting the replay group for it is an error."""
    module = tmp_path / "fixed_agent_module.py"
    module.write_text(
        "from sc2hrl.agents.greedy import GreedyAgent\n"
        "def build(spec, epsilon):\n"
        "    net = spec.build_network()\n"
        "    return GreedyAgent(net, spec.device)\n")
    import sys

    sys.path.insert(0, str(tmp_path))
    try:
        cfg = compose_cfg("train", [])
        OmegaConf.set_struct(cfg, False)
        cfg.agent = {"_target_": "fixed_agent_module.build"}
        env = build_env(cfg)
        with pytest.raises(ConfigError, match="replay group does not apply"):
            build_agent(cfg, env, torch.device("cpu"))
        cfg.replay = None
        actor = build_agent(cfg, env, torch.device("cpu"))  # a new agent: one module, one config node
        assert isinstance(actor, Actor) and not isinstance(actor, Agent)
    finally:
        sys.path.remove(str(tmp_path))


def test_epsilon_greedy_is_the_greedy_choice_at_zero_and_uniform_at_one():
    rng = np.random.default_rng(0)
    obs = np.zeros((4000, 1))
    greedy = lambda o: np.full(len(o), 2)  # noqa: E731
    assert (epsilon_greedy(rng, greedy, obs, 0.0, 5) == 2).all()
    uniform = epsilon_greedy(rng, greedy, obs, 1.0, 5)
    assert set(np.unique(uniform)) == set(range(5)) and abs(np.mean(uniform == 2) - 0.2) < 0.03
    mixed = epsilon_greedy(rng, greedy, obs, 0.5, 5)
    assert abs(np.mean(mixed == 2) - (0.5 + 0.5 / 5)) < 0.03


def test_epsilon_greedy_random_actions_are_uniform_at_a_small_epsilon():
    """The random action comes from the same draw as the decision to explore: still uniform."""
    picks = epsilon_greedy(np.random.default_rng(3), lambda o: np.full(len(o), -1), np.zeros((60000, 1)), 0.1, 5)
    explored = picks[picks >= 0]
    assert abs(len(explored) / len(picks) - 0.1) < 0.005
    assert np.abs(np.bincount(explored, minlength=5) / len(explored) - 0.2).max() < 0.02


def test_epsilon_greedy_on_one_row_draws_as_on_a_batch():
    """One env's shortcut takes the batch path's actions from the same draws (and leaves the same
    generator state): the batch path's formula on rng.random(1), step by step."""
    ours, ref = np.random.default_rng(9), np.random.default_rng(9)
    greedy = lambda o: np.array([4])  # noqa: E731
    for eps in [0.9] * 300 + [0.05] * 300:
        u = ref.random(1)
        want = np.where(u < eps, np.minimum((u * (5 / eps)).astype(np.int64), 4), greedy(None))
        got = epsilon_greedy(ours, greedy, np.zeros((1, 3)), eps, 5)
        assert got.dtype == np.int64 and got.shape == (1,) and got[0] == want[0]
    assert ours.bit_generator.state == ref.bit_generator.state


def test_agent_spec_builds_the_network_for_its_sizes():
    made = []
    spec = AgentSpec((3,), 4, network=lambda shape, n: made.append((tuple(shape), n)) or torch.nn.Linear(3, n))
    assert spec.build_network().out_features == 4 and spec.replace(n_actions=7).build_network().out_features == 7
    assert made == [((3,), 4), ((3,), 7)]
