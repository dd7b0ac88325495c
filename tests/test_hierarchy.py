"""Skills, the HDRLN agent's skill transitions, the multi-head student and distillation."""

import math

import numpy as np
import pytest
import torch
import torch.nn.functional as F
from omegaconf import OmegaConf

from sc2hrl.agents.dqn import DQNAgent
from sc2hrl.agents.hdrln import HDRLNAgent
from sc2hrl.agents.skills import ActionSkill, PrimitiveSkill, ScriptedSkill, Skill, VectorPolicySkill
from sc2hrl.engine.functions import SCREEN_FUNCTIONS
from sc2hrl.envs import objectives
from sc2hrl.envs.action_spaces import CompassActions
from sc2hrl.envs.observations import PLAYER_RELATIVE, UNIT_TYPE, ScreenGeometry
from sc2hrl.envs.target_actions import TargetActions
from sc2hrl.learning import DQNPolicy, ReplayBuffer
from sc2hrl.learning.distill import agreement, distillation_loss
from sc2hrl.loops.distill import Teacher, primitive_head_spec, step_loss, teacher_turn
from sc2hrl.networks import MLP
from sc2hrl.networks.multihead import PRIMITIVE, MultiHeadNet, count_parameters

GEOMETRY = ScreenGeometry(64)
MOVE, ATTACK = SCREEN_FUNCTIONS["Move_screen"], SCREEN_FUNCTIONS["Attack_screen"]


def screen(beacon=None, shards=(), enemies=(), army=(20, 20)):
    s = np.zeros((27, 64, 64), np.int32)
    s[PLAYER_RELATIVE][army[1], army[0]] = 1
    if beacon:
        s[UNIT_TYPE][beacon[1], beacon[0]] = objectives.BEACON_TYPE
        s[PLAYER_RELATIVE][beacon[1], beacon[0]] = 3
    for x, y in shards:
        s[UNIT_TYPE][y, x] = objectives.SHARD_TYPE
        s[PLAYER_RELATIVE][y, x] = 3
    for x, y in enemies:
        s[PLAYER_RELATIVE][y, x] = 4
        s[8][y, x] = 100
    return s


def info(**kw):
    return {"screen": screen(**kw), "army_xy": (20.5, 20.5)}


# -- env parts ---------------------------------------------------------------------------------
def test_target_actions_round_trip_and_functions():
    space = TargetActions(["Move_screen", "Attack_screen"]).bind(GEOMETRY)
    h, w = GEOMETRY.shape
    assert space.n == 2 * h * w
    for function_id in (MOVE, ATTACK):
        for pixel in [(3, 3), (60, 44), (30, 20)]:
            i = space.index_of(function_id, pixel)
            assert space.function_of(i) == function_id and space.target(i, None) == pixel
    assert space.index_of(MOVE, (0, 100)) == space.index_of(MOVE, GEOMETRY.clamp(0, 100))  # clamped
    for i in range(0, space.n, 97):
        assert GEOMETRY.contains(*space.target(i, None))
    with pytest.raises(ValueError, match="not among"):
        TargetActions(["Move_screen"]).bind(GEOMETRY).index_of(ATTACK, (10, 10))


def test_objectives_on_hand_made_screens():
    s = screen(beacon=(30, 30), shards=[(10, 10), (40, 40)], enemies=[(50, 12)])
    assert all(objectives.present(s, o) for o in objectives.OBJECTIVES)
    assert objectives.goal(s, "beacon", None) == (30.5, 30.5)
    assert objectives.goal(s, "shards", (38, 38)) == (40.5, 40.5)  # the nearest shard
    assert objectives.goal(s, "enemies", None) == (50.5, 12.5)
    empty = screen()
    assert not any(objectives.present(empty, o) for o in objectives.OBJECTIVES)
    assert objectives.goal(empty, "beacon", None) is None
    with pytest.raises(ValueError, match="unknown objective"):
        objectives.check("gas")


def test_objective_channels_show_one_objective():
    part = objectives.ObjectiveChannels("beacon", 64, 64).bind(GEOMETRY)
    obs = part({"feature_screen": screen(beacon=(30, 30), shards=[(10, 10)])})
    assert obs.shape == (2, 42, 58)[:1] + (64, 64) and obs.dtype == np.uint8
    assert obs[1].sum() > 0 and obs[0].sum() > 0
    no_beacon = part({"feature_screen": screen(shards=[(10, 10)])})
    assert no_beacon[1].sum() == 0  # shards are invisible to the beacon skill
    assert objectives.ObjectiveChannels("enemies", hp_levels=4).channels == 3


def test_objective_channels_army_reach_adds_the_closeness_to_the_army_centre():
    part = objectives.ObjectiveChannels("shards", 20, 20, hp_levels=4, army_reach=20).bind(GEOMETRY)
    assert part.channels == 4 and part.high == 20 and part.space.shape == (4, 20, 20)
    one = part({"feature_screen": screen(shards=[(40, 30)], army=(20, 20))})
    (r, c), = np.argwhere(one[0])
    near = one[3]
    assert near[r, c] == 20 and near.max() == 20  # the peak on the one own unit's cell
    assert near[r, c + 3] == 17 and near[r + 4, c + 3] == 15  # 20 - distance in cells
    assert np.array_equal(one[:3], objectives.ObjectiveChannels("shards", 20, 20, hp_levels=4).bind(GEOMETRY)(
        {"feature_screen": screen(shards=[(40, 30)], army=(20, 20))}))  # the other channels unchanged
    two_screens = screen(army=(10, 20))
    two_screens[objectives.ob.PLAYER_RELATIVE][20, 40] = 1  # a second own unit
    two = part.batch(np.stack([two_screens, screen(army=(20, 20))]))
    cells = np.argwhere(two[0, 0])
    centre = cells.mean(axis=0)
    peak = np.argwhere(two[0, 3] == two[0, 3].max())
    assert np.abs(peak - centre).max() <= 1.0 and two[0, 3][tuple(cells[0])] < 20  # between the two units
    assert np.array_equal(two[1], part({"feature_screen": screen(army=(20, 20))}))  # batch == one by one
    empty = screen(army=(20, 20))
    empty[objectives.ob.PLAYER_RELATIVE][:] = 0
    assert not part({"feature_screen": empty})[3].any()  # no own unit, no centre
    with pytest.raises(ValueError, match="army_reach"):
        objectives.ObjectiveChannels("shards", army_reach=-1)


def test_objective_map_gives_each_objective_its_own_channel():
    part = objectives.ObjectiveMap(height=64, width=64).bind(GEOMETRY)
    obs = part({"feature_screen": screen(beacon=(30, 30), shards=[(10, 10)])})
    assert obs.shape == (4, 64, 64) and obs.dtype == np.uint8
    own, beacon, shards, enemies = (obs[c] > 0 for c in range(4))
    assert own.any() and beacon.any() and shards.any() and not enemies.any()
    assert not (beacon & shards).any()  # both "neutral" in player_relative, apart here
    only_shards = part({"feature_screen": screen(shards=[(10, 10)])})
    assert not only_shards[1].any() and np.array_equal(only_shards[2], obs[2])
    hp = objectives.ObjectiveMap(["enemies"], 20, 20, hp_levels=4)
    assert hp.channels == 3 and hp.high == 4 and hp.space.shape == (3, 20, 20)
    for bad in (["gas"], [], ["beacon", "beacon"]):
        with pytest.raises(ValueError, match="objective"):
            objectives.ObjectiveMap(bad)


def test_skill_termination_and_scripted_commands():
    skill = ScriptedSkill("beacon", max_steps=5, geometry=GEOMETRY)
    assert skill.act(info(beacon=(30, 30))) == (MOVE, (30, 30))
    assert skill.act(info()) is None
    assert not skill.terminated(info(beacon=(30, 30)), 4)
    assert skill.terminated(info(beacon=(30, 30)), 5)  # k limit
    assert skill.terminated(info(), 1)  # objective gone
    assert ScriptedSkill("enemies", geometry=GEOMETRY).act(info(enemies=[(50, 12)]))[0] == ATTACK
    compass = CompassActions(8, "Attack_screen").bind(GEOMETRY)
    up = PrimitiveSkill(compass, 0)
    assert up.act(info()) == (ATTACK, (20, 12)) and up.terminated(info(), 1)


# -- the HDRLN agent -------------------------------------------------------------------------
class FixedSkill(Skill):
    """Moves to one pixel for exactly ``length`` steps."""

    def __init__(self, name, length, pixel=(30, 30)):
        super().__init__(name, None, length)
        self.pixel = pixel

    def act_batch(self, infos):
        return [(MOVE, self.pixel)] * len(infos)


class TapeController(DQNAgent):
    """A DQN controller whose choices come from a script; every call is recorded."""

    def __init__(self, choices, tape, n_actions=2, **kw):
        net = MLP((2,), n_actions, hidden=(4,))
        policy = DQNPolicy(net, lambda p: torch.optim.SGD(p, lr=0.0), ReplayBuffer(100, (2,)), gamma=0.9)
        super().__init__(policy, n_actions, lambda n: 0.0, learning_starts=10_000, **kw)
        self.choices, self.tape = list(choices), tape

    def act_batch(self, obs, infos=None, streams=None, masks=None, explore_masks=None):
        self.tape.append(("controller", len(obs)))
        self.masks, self.explore_masks = masks, explore_masks
        return np.array([self.choices.pop(0) for _ in range(len(obs))])


def make_agent(choices, tape, lengths=(1, 3), num_envs=1):
    controller = TapeController(choices, tape)
    options = [FixedSkill(f"opt{i}", n, (10 + i, 10)) for i, n in enumerate(lengths)]
    return HDRLNAgent(controller, options, TargetActions().bind(GEOMETRY), num_envs=num_envs)


def run_steps(agent, rewards, tape, ends=None, truncs=None):
    """Drive the agent for len(rewards) steps of one env; observations are [t, t]."""
    ends = ends or {}
    truncs = truncs or {}
    env_actions = agent.env_actions
    t_obs = 0
    for t, r in enumerate(rewards):
        obs = np.array([[t_obs, t_obs]], np.float32)
        action = agent.act_batch(obs, [info()])[0]
        tape.append(("env", env_actions.target(action, None)))
        next_obs = np.array([[t_obs + 1, t_obs + 1]], np.float32)
        agent.observe_batch(obs, [action], [r], next_obs, [t in ends], [t in truncs])
        t_obs = 0 if (t in ends or t in truncs) else t_obs + 1


def test_toy_options_answer_env_actions_and_a_toy_skill_acts_on_the_observation():
    """On a toy problem (no screen, env_actions None): an ActionSkill is its env action for one
    step; a VectorPolicySkill acts greedily on each row's observation for max_steps steps, and its
    skill transition spans those steps with the discounted return."""
    tape = []
    controller = TapeController([2, 0], tape, n_actions=3)
    # the skill's Q: action 2 where obs[0] > 0, else action 1
    skill = VectorPolicySkill("toy", lambda x: torch.stack([0 * x[:, 0], 0.5 + 0 * x[:, 0], x[:, 0]], 1), 3,
                              max_steps=3)
    agent = HDRLNAgent(controller, [ActionSkill(0), ActionSkill(1), skill], None)
    obs_seq = [1.0, -1.0, 2.0, 0.0]
    actions = []
    for x in obs_seq:
        obs = np.array([[x, 0.0]], np.float32)
        actions.append(int(agent.act_batch(obs, [{}])[0]))
        agent.observe_batch(obs, actions[-1:], [1.0], np.array([[0.0, 0.0]], np.float32), [False], [False])
    assert actions == [2, 1, 2, 0]  # the skill for 3 steps (on obs 1, -1, 2), then action 0
    assert [c for c in tape if c[0] == "controller"] == [("controller", 1)] * 2
    replay = controller.policy.replay
    assert replay.size == 1 and int(replay.k[0]) == 3 and replay.reward[0].item() == pytest.approx(1 + 0.9 + 0.81)
    with pytest.raises(ValueError, match="observations"):
        skill.act_batch([{}])


def test_a_chosen_skill_keeps_control_until_it_terminates():
    tape = []
    agent = make_agent([1, 0, 1], tape)
    run_steps(agent, [0.0] * 5, tape)
    assert tape == [("controller", 1), ("env", (11, 10)), ("env", (11, 10)), ("env", (11, 10)),
                    ("controller", 1), ("env", (10, 10)),
                    ("controller", 1), ("env", (11, 10))]
    assert agent.running(0) == "opt1"
    stats = agent.pop_stats()
    assert stats["options/choice_opt1"] == pytest.approx(2 / 3) and stats["options/length_opt1"] == 3


def test_skill_transition_return_and_k_exact():
    tape = []
    agent = make_agent([1, 0, 1], tape)
    run_steps(agent, [1.0, 2.0, 3.0, 5.0, 7.0], tape)
    rb = agent.controller.policy.replay
    assert len(rb) == 2
    assert rb.reward[0].item() == pytest.approx(1 + 0.9 * 2 + 0.81 * 3) and rb.k[0].item() == 3
    assert rb.obs[0].tolist() == [0, 0] and rb.next_obs[0].tolist() == [3, 3] and rb.terminated[0].item() == 0
    assert rb.reward[1].item() == 5.0 and rb.k[1].item() == 1 and rb.next_obs[1].tolist() == [4, 4]


@pytest.mark.parametrize("kind", ["terminated", "truncated"])
def test_skill_cut_by_the_episode_end(kind):
    tape = []
    agent = make_agent([1, 1], tape)
    ends = {1} if kind == "terminated" else {}
    truncs = {1} if kind == "truncated" else {}
    run_steps(agent, [1.0, 2.0, 4.0], tape, ends=ends, truncs=truncs)
    rb = agent.controller.policy.replay
    assert rb.k[0].item() == 2 and rb.reward[0].item() == pytest.approx(1 + 0.9 * 2)
    assert rb.next_obs[0].tolist() == [2, 2]
    assert rb.terminated[0].item() == (1.0 if kind == "terminated" else 0.0)  # truncation bootstraps
    assert [e for e in tape if e[0] == "controller"] == [("controller", 1)] * 2  # a fresh choice after reset
    assert agent.running(0) == "opt1"


def test_smdp_target_uses_gamma_power_k():
    net = MLP((2,), 2, hidden=(4,))
    policy = DQNPolicy(net, lambda p: torch.optim.SGD(p, lr=0.1), ReplayBuffer(10, (2,)), gamma=0.9, double_dqn=False)
    s2 = torch.tensor([[1.0, 2.0]])
    best = policy.target(s2).max(dim=1).values
    k = torch.tensor([3.0])
    y = policy.td_target(torch.tensor([2.71]), s2, torch.tensor([0.0]), k)
    assert torch.allclose(y, 2.71 + 0.9 ** 3 * best)
    assert torch.allclose(policy.td_target(torch.tensor([2.71]), s2, torch.tensor([1.0]), k), torch.tensor([2.71]))


def test_evaluation_streams_are_apart_from_training_streams():
    tape = []
    agent = make_agent([1, 1, 1], tape)
    run_steps(agent, [0.0], tape)  # training: opt1 runs in stream 0
    agent.eval()
    agent.act_batch(np.zeros((1, 2), np.float32), [info()], streams=[0])
    assert agent.running(0) == "opt1"
    agent.reset_streams([0])
    assert agent.running(0) is None
    agent.train()
    assert agent.running(0) == "opt1"  # the training option was not cut


# -- multi-head student and distillation ------------------------------------------------------
def test_added_head_leaves_old_heads_unchanged_with_a_frozen_trunk():
    torch.manual_seed(0)
    net = MultiHeadNet((2, 6, 6), [{"n_actions": 36}, {"n_actions": 9, "grid": [3, 3]}])
    x = torch.rand(32, 2, 6, 6)
    before = [net(x, h).detach().clone() for h in range(2)]
    new = net.add_head(36)
    opt = torch.optim.Adam(net.heads[new].parameters(), lr=1e-2)
    for _ in range(20):
        loss = net(x, new).pow(2).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
    assert all(torch.equal(net(x, h), b) for h, b in enumerate(before))
    opt = torch.optim.Adam(list(net.trunk.parameters()) + list(net.heads[new].parameters()), lr=1e-2)
    for _ in range(20):
        loss = net(x, new).pow(2).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
    drift = (net(x, 0) - before[0]).abs().mean().item()
    assert drift > 1e-4  # an unfrozen trunk moves the old heads (distill.py measures by how much)


def test_growing_with_rehearsal_keeps_the_old_head_a_free_trunk_alone_forgets():
    """distill.rehearse: a grown student with a free trunk keeps distilling the old teacher, so the
    old head keeps its teacher's greedy actions; trained on the new teacher alone it loses them."""
    from types import SimpleNamespace

    from sc2hrl.loops.distill import train_student, trainable

    def make_teacher(seed, n_actions):
        g = torch.Generator().manual_seed(seed)
        obs = torch.rand(3000, 6, generator=g)
        w = torch.randn(6, n_actions, generator=g)
        return Teacher(f"t{seed}", OmegaConf.create({"network": {}}), None, obs, (obs - 0.5) @ w * 10, 2500)

    cfg = OmegaConf.create({"distill": {"steps": 1500, "switch_every": 1, "batch_size": 64, "loss": "kl",
                                        "tau": 0.01, "save_every": 10_000},
                            "optim": {"_target_": "torch.optim.Adam", "_partial_": True, "lr": 3e-3}, "seed": 0})
    old, new_teacher = make_teacher(1, 4), make_teacher(2, 4)
    bar = SimpleNamespace(update=lambda n: None)
    tb = SimpleNamespace(add_scalar=lambda *a: None)
    held = {}
    for rehearse in (False, True):
        torch.manual_seed(0)
        student = MultiHeadNet((6,), [{"n_actions": 4}], kind="mlp", hidden=[32])
        train_student(student, [old], [0], cfg, tb, list(student.parameters()), bar)
        first = agreement(student(old.obs[2500:], 0), old.q[2500:])
        new = student.add_head(4)
        params, train_on, heads = trainable(student, [old, new_teacher], 1, [new], False, rehearse)
        assert heads == ([0, new] if rehearse else [new]) and len(train_on) == (2 if rehearse else 1)
        train_student(student, train_on, heads, cfg, tb, params, bar)
        held[rehearse] = agreement(student(old.obs[2500:], 0), old.q[2500:])
        assert agreement(student(new_teacher.obs[2500:], new), new_teacher.q[2500:]) >= 0.85
    # measured: 0.97 before growing; 0.97 with rehearsal, 0.82 without
    assert first >= 0.9 and held[True] >= first - 0.03 and held[False] < held[True] - 0.1, (first, held)
    with pytest.raises(ValueError, match="freeze_trunk=false"):
        trainable(student, [old, new_teacher], 1, [new], True, True)


def test_multihead_spec_rebuilds_and_counts():
    net = MultiHeadNet((2, 20, 20), [{"n_actions": 400, "grid": [20, 20]}] * 3, channels=[16, 32])
    clone = MultiHeadNet(**net.spec())
    clone.load_state_dict(net.state_dict())
    x = torch.rand(4, 2, 20, 20)
    assert torch.equal(clone(x, 2), net(x, 2))
    assert count_parameters(net) == count_parameters(clone)
    with pytest.raises(ValueError, match="cells"):
        net.add_head(10, [3, 3])


@pytest.mark.parametrize("loss", ["kl", "nll", "mse"])
def test_student_reaches_the_teachers_greedy_actions(loss):
    torch.manual_seed(0)
    teachers = [torch.nn.Linear(16, 4), torch.nn.Linear(16, 6)]
    states = [torch.rand(3000, 1, 4, 4), torch.rand(3000, 1, 4, 4)]
    targets = [t(s.flatten(1)).detach() * 10 for t, s in zip(teachers, states)]
    student = MultiHeadNet((1, 4, 4), [{"n_actions": 4}, {"n_actions": 6}], kind="mlp", hidden=[64])
    opt = torch.optim.Adam(student.parameters(), lr=3e-3)
    for step in range(3000):
        j = step % 2
        idx = torch.randint(0, 2500, (128,))
        loss_value = distillation_loss(student(states[j][idx], j), targets[j][idx], loss, 0.01)
        opt.zero_grad()
        loss_value.backward()
        opt.step()
    for j in range(2):
        assert agreement(student(states[j][2500:], j), targets[j][2500:]) >= 0.95


def test_distillation_losses_are_zero_at_the_teacher():
    q = torch.tensor([[1.0, 3.0, 2.0]])
    assert distillation_loss(q, q, "mse").item() == 0
    assert distillation_loss(q * 100, q, "kl", tau=0.01).item() == pytest.approx(0, abs=1e-5)
    with pytest.raises(ValueError, match="distill.loss"):
        distillation_loss(q, q, "l1")


def test_the_reports_distillation_loss_in_exact_numbers():
    teacher = torch.tensor([[1.0, 0.0], [0.0, 0.0]])
    student = torch.tensor([[0.5, 0.5], [1.0, 0.0]])
    p = math.e / (1 + math.e)  # softmax([1, 0]) = [p, 1 - p]
    want = (2 * (p - 0.5) ** 2 + (0.5 - 1.0) ** 2 + 0.5 ** 2) / 2  # summed over actions, mean over rows
    assert distillation_loss(student, teacher, "softmax_mse", tau=1.0).item() == pytest.approx(want, rel=1e-6)
    # tau 0.5 doubles the teacher's logits: softmax([2, 0]) on the first row
    p2 = math.e ** 2 / (1 + math.e ** 2)
    want2 = (2 * (p2 - 0.5) ** 2 + 0.5) / 2
    assert distillation_loss(student, teacher, "softmax_mse", tau=0.5).item() == pytest.approx(want2, rel=1e-6)
    assert distillation_loss(F.softmax(teacher / 0.01, 1), teacher, "softmax_mse").item() == pytest.approx(0, abs=1e-7)
    with pytest.raises(ValueError, match="tau"):
        distillation_loss(student, teacher, "softmax_mse", tau=0)


def test_the_primitive_head_learns_from_every_teachers_minibatch_in_exact_numbers():
    """One minibatch of teacher 1: the loss is head 1's plus the primitive head's on the same states,
    and the gradient reaches head 1, the primitive head and the trunk, never head 0."""
    from types import SimpleNamespace

    torch.manual_seed(0)
    net = MultiHeadNet((5,), [{"n_actions": 3}, {"n_actions": 3}], kind="mlp", hidden=[8],
                       primitive={"n_actions": 3})
    obs, teacher_q = torch.rand(4, 5), torch.rand(4, 3)
    d = SimpleNamespace(loss="mse", tau=0.01)
    loss = step_loss(net, obs, teacher_q, 1, d)
    want = F.mse_loss(net(obs, 1), teacher_q) + F.mse_loss(net(obs, PRIMITIVE), teacher_q)
    assert loss.item() == pytest.approx(want.item(), rel=1e-6)
    loss.backward()
    assert net.heads[0].weight.grad is None
    assert net.heads[1].weight.grad.abs().sum() > 0 and net.primitive.weight.grad.abs().sum() > 0
    # without the head, the loss is the own head's alone
    plain = MultiHeadNet(**{**net.spec(), "primitive": None})
    plain.load_state_dict({k: v for k, v in net.state_dict().items() if not k.startswith("primitive")})
    assert step_loss(plain, obs, teacher_q, 1, d).item() == pytest.approx(F.mse_loss(net(obs, 1), teacher_q).item())
    # the spec rebuilds the head; a second one is refused; a student without one says so
    clone = MultiHeadNet(**net.spec())
    clone.load_state_dict(net.state_dict())
    assert torch.equal(clone(obs, PRIMITIVE), net(obs, PRIMITIVE))
    with pytest.raises(ValueError, match="already"):
        net.add_primitive_head(3)
    with pytest.raises(ValueError, match="primitive_head=true"):
        plain(obs, PRIMITIVE)


def test_the_primitive_head_needs_teachers_of_one_action_space():
    def teacher(n, grid=None):
        cfg = OmegaConf.create({"env": {"id": "x"}, "network": {"grid": grid}})
        return Teacher("run", cfg, None, torch.zeros(1, 4), torch.zeros(1, n), 1)

    assert primitive_head_spec([teacher(3), teacher(3)]) == {"n_actions": 3, "grid": None}
    assert primitive_head_spec([teacher(400, [20, 20])] * 2) == {"n_actions": 400, "grid": [20, 20]}
    with pytest.raises(ValueError, match="one action space"):
        primitive_head_spec([teacher(3), teacher(4)])


def test_teacher_switch_period():
    assert [teacher_turn(s, 3) for s in range(6)] == [0, 1, 2, 0, 1, 2]
    assert [teacher_turn(s, 3, switch_every=2) for s in range(8)] == [0, 0, 1, 1, 2, 2, 0, 0]
    assert [teacher_turn(s, 2, switch_every=5) for s in range(11)] == [0] * 5 + [1] * 5 + [0]


def test_initiation_sets_mask_the_controllers_choice():
    from sc2hrl.agents.base import epsilon_greedy

    rng = np.random.default_rng(0)
    mask = np.array([[True, False, True, False]] * 2000)
    picks = epsilon_greedy(rng, lambda x: np.zeros(len(x), np.int64), np.zeros((2000, 1)), 1.0, 4, mask)
    assert set(np.unique(picks)) == {0, 2}  # uniform over the allowed options only
    assert abs((picks == 0).mean() - 0.5) < 0.05
    controller = TapeController([], [])
    obs = np.array([[0.3, 1.0]], np.float32)
    with torch.no_grad():
        q = controller.policy(controller.to_tensor(obs))
    best, other = int(q.argmax()), 1 - int(q.argmax())
    only_other = np.zeros((1, 2), bool)
    only_other[0, other] = True
    assert controller.greedy(obs)[0] == best and controller.greedy(obs, only_other)[0] == other
    assert DQNAgent.act_batch(controller.eval(), obs, masks=only_other)[0] == other


def test_hdrln_offers_only_the_skills_whose_objective_is_on_screen():
    tape = []
    controller = TapeController([0, 0], tape)
    options = [FixedSkill("always", 1), ScriptedSkill("beacon", geometry=GEOMETRY)]
    agent = HDRLNAgent(controller, options, TargetActions().bind(GEOMETRY), initiation_sets=True)
    agent.act_batch(np.zeros((1, 2), np.float32), [info()])  # no beacon on screen
    assert controller.masks.tolist() == [[True, False]]
    agent.observe_batch(np.zeros((1, 2)), [0], [0.0], np.zeros((1, 2)), [False], [False])
    agent.act_batch(np.zeros((1, 2), np.float32), [info(beacon=(30, 30))])
    assert controller.masks.tolist() == [[True, True]]
    plain = HDRLNAgent(TapeController([0], []), options, TargetActions().bind(GEOMETRY))
    plain.act_batch(np.zeros((1, 2), np.float32), [info()])
    assert plain.controller.masks is None  # initiation_sets off: every option may start


def test_explore_masks_restrict_only_the_random_choices():
    """DQNAgent.act_batch(explore_masks=): exploring rows draw among the allowed actions, greedy
    rows keep the unmasked argmax even where it is not allowed."""
    controller = TapeController([], [])
    obs = np.tile(np.array([[0.3, 1.0]], np.float32), (4000, 1))
    with torch.no_grad():
        best = int(controller.policy(controller.to_tensor(obs[:1])).argmax())
    only_other = np.zeros((len(obs), 2), bool)
    only_other[:, 1 - best] = True
    controller.epsilon = lambda n: 0.5
    picks = DQNAgent.act_batch(controller.train(), obs, explore_masks=only_other)
    # half explore (all of them pick the allowed action), half are greedy (the disallowed best)
    assert abs((picks == best).mean() - 0.5) < 0.04 and abs((picks == 1 - best).mean() - 0.5) < 0.04
    masked = DQNAgent.act_batch(controller, obs, masks=only_other)
    assert (masked == 1 - best).all()  # masks bind the greedy choice as well


def test_hdrln_explores_only_options_that_may_start_when_asked():
    options = [FixedSkill("always", 1), ScriptedSkill("beacon", geometry=GEOMETRY)]
    zero = np.zeros((1, 2), np.float32)
    for flag in (True, False):
        controller = TapeController([0, 0], [])
        agent = HDRLNAgent(controller, options, TargetActions().bind(GEOMETRY), explore_initiation=flag).train()
        agent.act_batch(zero, [info()])  # no beacon on screen
        assert controller.masks is None  # greedy choices stay free
        assert (controller.explore_masks.tolist() if flag else controller.explore_masks) == (
            [[True, False]] if flag else None)
        agent.observe_batch(zero, [0], [0.0], zero, [False], [False])
        agent.act_batch(zero, [info(beacon=(30, 30))])
        if flag:
            assert controller.explore_masks.tolist() == [[True, True]]
    controller = TapeController([0], [])
    agent = HDRLNAgent(controller, options, TargetActions().bind(GEOMETRY), explore_initiation=True).eval()
    agent.act_batch(zero, [info()])
    assert controller.explore_masks is None  # testing mode does not explore


def test_hdrln_clips_the_controllers_rewards_when_asked():
    """clip_rewards: each env reward enters the option's return clipped to [-1, 1]."""
    rewards = [10.0, -3.0, 0.5, 0.0]  # the 4th step's decision ends the 3-step option
    for clip, expected in ((False, 10.0 - 3.0 * 0.9 + 0.5 * 0.81), (True, 1.0 - 1.0 * 0.9 + 0.5 * 0.81)):
        tape = []
        controller = TapeController([0, 0], tape, n_actions=1)
        agent = HDRLNAgent(controller, [FixedSkill("three", 3)], TargetActions().bind(GEOMETRY),
                           clip_rewards=clip).train()
        run_steps(agent, rewards, tape)
        replay = controller.policy.replay
        assert len(replay) == 1 and float(replay.reward[0]) == pytest.approx(expected)
        assert float(replay.k[0]) == 3


def test_hdrln_charges_the_deliberation_cost_once_per_decision():
    """deliberation_cost: each stored option return is less the cost, once per option (a 3-step
    skill pays it once, three one-step primitives three times); a negative cost is refused."""
    rewards = [1.0, 0.0, 2.0, 0.0]  # the 4th step's decision ends the first option
    for options, expected in (([FixedSkill("three", 3)], [1.0 + 2.0 * 0.81 - 0.25]),
                              ([FixedSkill("one", 1)], [1.0 - 0.25, 0.0 - 0.25, 2.0 - 0.25])):
        tape = []
        controller = TapeController([0] * 4, tape, n_actions=1)
        agent = HDRLNAgent(controller, options, TargetActions().bind(GEOMETRY), deliberation_cost=0.25).train()
        run_steps(agent, rewards, tape)
        replay = controller.policy.replay
        assert replay.reward[:len(replay)].tolist() == pytest.approx(expected)
    with pytest.raises(ValueError, match="deliberation_cost"):
        HDRLNAgent(TapeController([0], [], n_actions=1), [FixedSkill("one", 1)], TargetActions().bind(GEOMETRY),
                   deliberation_cost=-1.0)


def test_hdrln_stores_the_next_states_initiation_sets_with_each_skill_transition():
    """With initiation_sets, a finished option's transition carries the options that may start in
    its s' (the target's max runs over those); without, none is stored."""
    options = [FixedSkill("always", 1), ScriptedSkill("beacon", geometry=GEOMETRY)]
    for sets in (True, False):
        controller = TapeController([0, 0, 0], [])
        agent = HDRLNAgent(controller, options, TargetActions().bind(GEOMETRY), initiation_sets=sets)
        agent.train()
        obs = np.zeros((1, 2), np.float32)
        for screen_info in (info(), info(beacon=(30, 30)), info()):
            action = agent.act_batch(obs, [screen_info])
            agent.observe_batch(obs, action, [1.0], obs, [False], [False])
        replay = controller.policy.replay
        if sets:  # the first option ended where the beacon was on screen, the second where it was not
            assert len(replay) == 2 and replay.next_mask[:2].tolist() == [[True, True], [True, False]]
        else:
            assert len(replay) == 2 and replay.next_mask is None
    long = HDRLNAgent(TapeController([0], [], n_actions=1), [FixedSkill("long", 3)], TargetActions().bind(GEOMETRY),
                      initiation_sets=True).train()
    for _ in range(2):  # the second call has no free stream: nothing to mask
        long.act_batch(np.zeros((1, 2), np.float32), [info()])
        long.observe_batch(np.zeros((1, 2)), [0], [0.0], np.zeros((1, 2)), [False], [False])


def test_option_stats_say_where_the_controller_chose_a_skill():
    """options/present_<skill>: the share of decisions with its objective on screen;
    options/chosen_present_<skill>: the share of its own choices made there (training only)."""
    tape = []
    controller = TapeController([1, 1, 0, 1], tape)
    options = [FixedSkill("always", 1), ScriptedSkill("beacon", max_steps=1, geometry=GEOMETRY)]
    agent = HDRLNAgent(controller, options, TargetActions().bind(GEOMETRY))
    zero = np.zeros((1, 2), np.float32)
    for screen_info in (info(beacon=(30, 30)), info(), info(beacon=(30, 30)), info(beacon=(40, 40))):
        agent.act_batch(zero, [screen_info])
        agent.observe_batch(zero, [0], [0.0], zero, [False], [False])
    stats = agent.pop_stats()
    assert stats["options/choice_scripted_beacon"] == pytest.approx(3 / 4)
    assert stats["options/present_scripted_beacon"] == pytest.approx(3 / 4)  # 3 of 4 decisions had one
    assert stats["options/chosen_present_scripted_beacon"] == pytest.approx(2 / 3)  # chosen once without
    assert "options/present_always" not in stats  # no objective: always available
    assert not any(k.startswith("options/") for k in agent.pop_stats())  # counters were reset
    agent.eval()
    controller.choices = [1]
    agent.act_batch(zero, [info()])
    assert not any(k.startswith("options/") for k in agent.pop_stats())  # testing mode counts nothing


def test_a_test_epsilon_draws_random_options_at_decisions_only_and_within_the_initiation_sets():
    """HDRLNAgent.with_test_epsilon (evaluate.py epsilon= on an HDRLN run): in testing mode a uniform
    option replaces the controller's greedy choice with that probability per decision; a running
    skill keeps control, the initiation sets bound the random choices, and epsilon 0 stays greedy."""
    options = [FixedSkill("one", 1), FixedSkill("three", 3, (11, 10)), ScriptedSkill("beacon", geometry=GEOMETRY)]
    zero = np.zeros((1, 2), np.float32)

    def play(epsilon, steps=3000):
        """The (option, steps it ran) of each decision over ``steps`` steps without a beacon on screen."""
        agent = HDRLNAgent(TapeController([0] * steps, [], n_actions=3), options, TargetActions().bind(GEOMETRY),
                           initiation_sets=True).eval().with_test_epsilon(epsilon, seed=3)
        runs = []
        for _ in range(steps):
            agent.act_batch(zero, [info()])  # options 0 and 1 may start, the beacon skill may not
            run = agent._streams[False][0]
            if not runs or runs[-1][0] is not run:
                runs.append([run, 0])
            runs[-1][1] += 1
        return [(run.option, n) for run, n in runs[:-1]]

    assert play(0.0) == [(0, 1)] * 2999  # greedy: the controller's option 0 at every step
    runs = play(0.5)
    options_chosen = [o for o, _ in runs]
    assert 2 not in options_chosen  # never the skill whose objective is absent
    # the controller says 0; half of the decisions draw uniformly among {0, 1}: a quarter pick option 1
    assert 0.2 < np.mean([o == 1 for o in options_chosen]) < 0.3
    assert all(n == (3 if o == 1 else 1) for o, n in runs)  # a chosen 3-step skill runs its 3 steps, never cut
    with pytest.raises(ValueError, match="epsilon"):
        HDRLNAgent(TapeController([], [], n_actions=3), options, None).with_test_epsilon(1.5)
