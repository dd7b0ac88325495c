"""action_space.mask_own_cell=true with the army commanded as one (sc2hrl/envs/masks.py)."""

import numpy as np
import pytest
import torch
from hydra import compose, initialize_config_dir

from sc2hrl.config.store import register_configs
from sc2hrl.envs.action_spaces import GridActions
from sc2hrl.envs.batched import BatchedMinigameEnv
from sc2hrl.envs.masks import ArmyCellMask, cell_actions
from sc2hrl.envs.minigame import make_minigame
from sc2hrl.envs.objectives import ObjectiveChannels
from sc2hrl.envs.observations import ScreenGeometry, UnitLayer
from sc2hrl.envs.view import see
from sc2hrl.wiring.envs import build_env
from tests.conftest import ROOT


def compose_train(*overrides):
    register_configs()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base=None):
        return compose("train", overrides=list(overrides))


def test_every_playable_pixel_has_one_observation_cell_and_one_action():
    part = ObjectiveChannels("shards", 20, 20).bind(ScreenGeometry(64))
    blocked = cell_actions(part, GridActions(20, 20).bind(part.geometry))
    assert blocked.shape == (400, 400) and blocked.any(axis=1).all()  # every cell overlaps an action cell
    assert set(blocked.sum(axis=1).tolist()) <= {1, 2, 4}  # edges shifted: two or four


def test_the_army_may_not_be_sent_to_a_cell_it_stands_in():
    """On the façade: once the army has walked to a cell and stands there, that cell's action is not
    allowed; far cells are, and actions without a cell (the grid's no-op) always are."""
    actions = GridActions(20, 20, noop=True)
    env = make_minigame("CollectMineralShards", action_space=actions, observation=ObjectiveChannels("shards", 20, 20))
    mask = ArmyCellMask(env.observation, env.actions)
    obs, info = env.reset(seed=4)
    target = 7 * 20 + 9
    for _ in range(12):  # both marines walk to the centre of action cell `target` and stay
        obs, _, _, _, info = env.step(target)
    allowed = mask(torch.as_tensor(obs[None]).float())[0].numpy()
    assert not allowed[env.actions.action_for(None, info["army_xy"])] and not allowed[target]
    assert allowed[19 * 20 + 0] and allowed[400]  # a far corner, the no-op
    assert 1 <= (~allowed).sum() <= 8
    empty = np.zeros((1, *obs.shape), np.float32)
    assert mask(torch.as_tensor(empty)).all()  # no own unit: every action allowed


def test_the_batched_core_carries_the_same_mask_and_the_config_builds_it():
    grid = GridActions(20, 20)
    grid.mask_own_cell = True
    envs = see(BatchedMinigameEnv("CollectMineralShards", 3, action_space=grid,
                                  observation=ObjectiveChannels("shards", 20, 20), seed=2))
    obs, _ = envs.reset(seed=3)
    allowed = envs.action_mask(torch.as_tensor(obs).float()).numpy()
    assert allowed.shape == (3, 400) and (~allowed).any(axis=1).all()  # each world: its marines' cells
    own = obs[:, 0].reshape(3, -1) > 0
    blocked = cell_actions(envs.unwrapped.observation, envs.unwrapped.actions)
    assert np.array_equal(~allowed, (own[:, :, None] & blocked[None]).any(axis=1))
    cfg = compose_train("experiment=ablations/best_grid_cms", "action_space.mask_own_cell=true")
    env = build_env(cfg)
    from sc2hrl.wiring.envs import action_mask_of

    assert isinstance(action_mask_of(env), ArmyCellMask)
    cfg = compose_train("experiment=ablations/best_grid_cms", "action_space.mask_own_cell=true", "env.batched=true",
                        "env.num_envs=2")
    assert isinstance(action_mask_of(build_env(cfg)), ArmyCellMask)


def test_the_mask_needs_an_own_unit_channel_and_a_grid():
    env = make_minigame("CollectMineralShards", action_space=GridActions(20, 20), observation=UnitLayer(20, 20))
    with pytest.raises(ValueError, match="own-unit channel"):
        ArmyCellMask(env.observation, env.actions)
    with pytest.raises(ValueError, match="grid and screen actions"):
        build_env(compose_train("experiment=ablations/best_grid_cms", "action_space=compass", "action_space.mask_own_cell=true"))


def test_the_dqn_agent_acts_and_bootstraps_off_the_army_cells():
    from sc2hrl.wiring.agents import build_agent

    cfg = compose_train("experiment=ablations/best_grid_cms", "action_space.mask_own_cell=true")
    env = build_env(cfg)
    agent = build_agent(cfg, env, torch.device("cpu"))
    mask = agent.action_mask
    assert isinstance(mask, ArmyCellMask) and agent.policy.action_mask is mask
    obs, _ = env.reset(seed=1)
    x = torch.as_tensor(obs[None]).float()
    blocked = (~mask(x)[0]).nonzero().flatten().tolist()
    free = next(a for a in range(400) if a not in blocked)
    real_forward = agent.policy.network.forward

    def forward(t):  # Q = 100 on the army's cells, 1 on one free cell, 0 elsewhere
        q = torch.zeros(len(t), 400)
        q[:, blocked], q[:, free] = 100.0, 1.0
        return q + 0 * real_forward(t).sum()

    agent.policy.network.forward = forward
    agent.policy.target.forward = forward
    agent.eval()
    assert agent.act(obs) == free
    y = agent.policy.td_target(torch.zeros(1), x, torch.zeros(1), next_mask=agent.policy.next_masks(x, None))
    assert y.item() == pytest.approx(agent.policy.gamma * 1.0)  # max over the allowed cells: 1, not 100


def test_a_masked_run_acts_masked_as_a_skill_a_teacher_and_a_distilled_head(tmp_path):
    """A shards run trained with the mask keeps to it wherever it acts: its DSN-array skill and its
    distilled head put -inf exactly on the actions the mask forbids; distill.py runs on it."""
    from sc2hrl.envs.observations import ScreenGeometry as Geometry
    from sc2hrl.wiring.skills import array_skills, distilled_skills, load_q_network, run_action_mask
    from tests.conftest import DISTILL_TINY, SKILL_TINY, run_entry

    run, student = tmp_path / "shards", tmp_path / "student"
    run_entry("train.py", "experiment=ablations/skill_shards", "action_space.mask_own_cell=true", *SKILL_TINY,
              f"hydra.run.dir={run}")
    run_entry("distill.py", f"skills=[{run}]", *DISTILL_TINY, f"hydra.run.dir={student}")
    assert (student / "results" / "distill.csv").exists()
    cfg, base, _ = load_q_network(run)
    mask = run_action_mask(cfg, base)
    assert isinstance(mask, ArmyCellMask)
    env = build_env(cfg)
    obs, info = env.reset(seed=3)
    x = torch.as_tensor(obs[None]).float()
    forbidden = ~mask(x)[0]
    assert forbidden.any()
    geometry = Geometry(base.geometry.size)
    for skill in (array_skills([run], [], "latest", 40, 0.0, geometry, "cpu", 0)[0],
                  distilled_skills(student, [], 40, 0.0, geometry, "cpu", 0)[0]):
        q = skill.q_values(x)[0]
        assert torch.isinf(q[forbidden]).all() and torch.isfinite(q[~forbidden]).all()
        assert forbidden[int(skill.choose(obs[None])[0])].item() is False
    plain_cfg, plain_base, _ = load_q_network(run)
    plain_cfg.action_space.mask_own_cell = False
    assert run_action_mask(plain_cfg, plain_base) is None
    out = tmp_path / "eval_objective"  # the same run tested with the other rule instead: evaluate.py's override
    run_entry("evaluate.py", f"run={run}", "episodes=1", "progress=false", "mask_own_cell=false",
              "mask_off_objective=true", f"hydra.run.dir={out}")
    assert (out / "evaluations.csv").exists()


def test_the_objective_mode_allows_only_the_clicks_onto_a_roach_and_the_expert_takes_them():
    """``mask_off_objective``: on DefeatRoaches the allowed actions are those onto a cell of the enemy
    channel (and the cell-less no-op); FocusFireExpert's every click is one of them; with no enemy in
    sight every action is allowed; with the own-cell rule as well, the army's cells go too."""
    from sc2hrl.agents.minigame_experts import FocusFireExpert

    actions = GridActions(20, 20, function="Attack_screen", noop=True)
    env = make_minigame("DefeatRoaches", action_space=actions, observation=ObjectiveChannels("enemies", 20, 20))
    mask = ArmyCellMask(env.observation, env.actions, own=False, objective=True)
    both = ArmyCellMask(env.observation, env.actions, own=True, objective=True)
    cells = cell_actions(env.observation, env.actions)
    expert = FocusFireExpert()
    obs, info = env.reset(seed=5)
    for _ in range(20):
        x = torch.as_tensor(obs[None]).float()
        allowed = mask(x)[0].numpy()
        enemy = obs[1].reshape(-1) > 0
        assert enemy.any()
        assert np.array_equal(allowed[:400], cells[enemy].any(axis=0)[:400]) and allowed[400]
        assert 1 <= allowed[:400].sum() <= 4 * 4 * 4  # 4 roaches, a few cells each
        own_cells = cells[obs[0].reshape(-1) > 0].any(axis=0)[:400]
        assert np.array_equal(both(x)[0].numpy()[:400], allowed[:400] & ~own_cells)
        action = expert(obs, info)
        assert allowed[action]
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    nothing = obs.copy()
    nothing[1] = 0
    assert mask(torch.as_tensor(nothing[None]).float()).all()  # no enemy in sight: all allowed


def test_the_objective_mode_is_built_from_config_and_refused_where_it_cannot_apply():
    from sc2hrl.wiring.envs import action_mask_of
    from sc2hrl.wiring.skills import run_action_mask

    cfg = compose_train("experiment=ablations/skill_roaches_dqfd", "action_space.mask_off_objective=true", "env.num_envs=2")
    mask = action_mask_of(build_env(cfg))
    assert isinstance(mask, ArmyCellMask) and mask.objective == 1 and mask.own is None
    skill_mask = run_action_mask(cfg, build_env(compose_train("experiment=ablations/skill_roaches_dqfd",
                                                              "env.batched=false", "env.num_envs=1")).unwrapped)
    assert skill_mask.objective == 1 and skill_mask.own is None  # a skill trained with it acts with it
    env = make_minigame("CollectMineralShards", action_space=GridActions(20, 20), observation=UnitLayer(20, 20))
    with pytest.raises(ValueError, match="objective-unit channel"):
        ArmyCellMask(env.observation, env.actions, own=False, objective=True)
    with pytest.raises(ValueError, match="per_unit=true: not supported"):
        build_env(compose_train("experiment=ablations/best_grid_cms", "action_space.per_unit=true", "env.use_feature_units=true",
                                "action_space.mask_off_objective=true"))
