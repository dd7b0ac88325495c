"""FrameReplayBuffer against the plain ReplayBuffer fed the same transitions (every index compared)."""

import numpy as np
import pytest
import torch
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from sc2hrl.learning import FrameReplayBuffer, ReplayBuffer
from sc2hrl.learning.nstep import NStepAccumulator
from sc2hrl.learning.replay import transition_bytes

SHAPE = (2, 3, 4)


def streams_of(rng, n_envs, steps, p_end=0.1, p_same_reset=0.2):
    """One-step transitions of ``n_envs`` interleaved streams, as the train loop produces them:
    after a termination or truncation the env is reset, so the next ``s`` is a fresh frame (or,
    sometimes, a reset frame equal to the last one). Yields (obs, a, r, next_obs, term, trunc)."""
    frame = lambda: rng.integers(0, 256, (n_envs, *SHAPE), dtype=np.uint8)  # noqa: E731
    obs = frame()
    for _ in range(steps):
        next_obs = frame()
        ends = rng.random(n_envs) < p_end
        term = ends & (rng.random(n_envs) < 0.5)
        trunc = ends & ~term
        yield obs, rng.integers(0, 5, n_envs), rng.normal(size=n_envs), next_obs, term, trunc
        reset = frame()
        same = rng.random(n_envs) < p_same_reset
        reset[same] = next_obs[same]
        obs = np.where(ends[:, None, None, None], reset, next_obs)


def assert_same_live(fb: FrameReplayBuffer, plain: ReplayBuffer):
    """The frame buffer's live transitions are the plain buffer's newest ones, field by field."""
    n = len(fb)
    assert 0 < n <= len(plain)
    got, want = fb.gather(torch.arange(n)), plain.gather(torch.arange(len(plain) - n, len(plain)))
    for name, g, w in zip(got._fields, got, want):
        assert (g is None and w is None) if name in ("next_mask", "expert") else torch.equal(g, w), name


def feed(fb, plain, n_envs, steps, seed, n_step=1, check_every=1):
    rng = np.random.default_rng(seed)
    acc = NStepAccumulator(n_step, 0.9, n_envs) if n_step > 1 else None
    for t, (o, a, r, no, term, trunc) in enumerate(streams_of(rng, n_envs, steps)):
        if acc is None:
            fb.add_batch(o, a, r, no, term)
            plain.add_batch(o, a, r, no, term)
        else:
            for i in range(n_envs):
                for tr in acc.push(i, o[i], a[i], r[i], no[i], term[i], trunc[i]):
                    fb.add(*tr[:6], stream=i)
                    plain.add(*tr[:6])
        if t % check_every == 0 and len(plain):
            assert_same_live(fb, plain)


@pytest.mark.parametrize("n_envs", [1, 4])
def test_equals_plain_buffer_over_many_wraps(n_envs):
    cap = 50
    # resets at 10% of the steps: a 30% frame margin covers them, so the buffer stays full
    fb = FrameReplayBuffer(cap, SHAPE, "uint8", streams=n_envs, frame_margin=0.3)
    plain = ReplayBuffer(cap, SHAPE, "uint8")
    feed(fb, plain, n_envs, steps=600, seed=n_envs)  # 12-48 wraps of the transition ring
    assert fb.written > 3 * fb.frame_capacity  # the frame ring wrapped too
    assert len(fb) == cap
    assert fb.written < 1.2 * fb.added  # ~1 frame per transition plus one per reset


def test_nstep_transitions_share_frames_and_equal_plain():
    cap, n_envs = 60, 3
    fb = FrameReplayBuffer(cap, SHAPE, "uint8", streams=n_envs, lookback=3)
    plain = ReplayBuffer(cap, SHAPE, "uint8")
    feed(fb, plain, n_envs, steps=400, seed=7, n_step=3)
    assert fb.written < 1.6 * fb.added  # shared: far below 2 frames per transition


def test_frame_pressure_evicts_oldest_and_never_serves_stale_frames():
    # no margin, a tiny reuse window and frequent resets: frames run out before transition slots
    cap = 40
    fb = FrameReplayBuffer(cap, SHAPE, "uint8", frame_margin=0.0, reuse_window=8, streams=2)
    plain = ReplayBuffer(cap, SHAPE, "uint8")
    rng = np.random.default_rng(3)
    sizes = []
    for o, a, r, no, term, _ in streams_of(rng, 2, 500, p_end=0.5, p_same_reset=0.0):
        fb.add_batch(o, a, r, no, term)
        plain.add_batch(o, a, r, no, term)
        assert_same_live(fb, plain)
        sizes.append(len(fb))
    assert min(sizes[100:]) > cap // 2 and max(sizes[100:]) < cap


@settings(max_examples=25, deadline=None)
@given(cap=st.integers(3, 30), n_envs=st.integers(1, 3), p_end=st.floats(0.0, 1.0),
       margin=st.sampled_from([0.0, 0.02, 0.5]), window=st.sampled_from([None, 6, 13]), seed=st.integers(0, 99))
def test_property_equals_plain(cap, n_envs, p_end, margin, window, seed):
    assume(2 * n_envs <= cap + int(np.ceil(margin * cap)))  # one add_batch must fit in the frames
    fb = FrameReplayBuffer(cap, SHAPE, "uint8", streams=n_envs, frame_margin=margin, reuse_window=window)
    plain = ReplayBuffer(cap, SHAPE, "uint8")
    rng = np.random.default_rng(seed)
    for o, a, r, no, term, _ in streams_of(rng, n_envs, 80, p_end=p_end):
        fb.add_batch(o, a, r, no, term)
        plain.add_batch(o, a, r, no, term)
        assert_same_live(fb, plain)


def test_state_dict_round_trip_then_both_go_on_alike():
    cap = 30
    rng = np.random.default_rng(0)
    data = list(streams_of(rng, 2, 120))
    a = FrameReplayBuffer(cap, SHAPE, "uint8", seed=5)
    for o, act, r, no, term, _ in data[:70]:
        a.add_batch(o, act, r, no, term)
    b = FrameReplayBuffer(cap, SHAPE, "uint8", seed=9)
    b.load_state_dict(a.state_dict())
    for o, act, r, no, term, _ in data[70:]:
        a.add_batch(o, act, r, no, term)
        b.add_batch(o, act, r, no, term)
    assert (a.written, a.added, len(a)) == (b.written, b.added, len(b))
    for x, y in zip(a.sample(64), b.sample(64)):
        assert (x is None and y is None) or torch.equal(x, y)
    with pytest.raises(ValueError, match="frames"):
        FrameReplayBuffer(cap + 1, SHAPE, "uint8").load_state_dict(a.state_dict())


def test_about_half_the_bytes_of_the_plain_buffer():
    shape = (1, 64, 84)
    fb, plain = FrameReplayBuffer(5000, shape, "uint8"), ReplayBuffer(5000, shape, "uint8")
    assert fb.nbytes() < 0.53 * plain.nbytes()
    assert fb.nbytes() == FrameReplayBuffer.footprint(5000, shape, "uint8") - 2 * np.prod(shape)  # no host copies yet


def test_report_replay_of_screens_fits_in_8_gib_and_too_big_is_refused():
    shape = (1, 64, 84)  # one 84 x 64 uint8 screen layer
    need = FrameReplayBuffer.footprint(1_500_000, shape, "uint8")
    assert need <= 8 * 2**30
    assert 1_500_000 * transition_bytes(shape, "uint8") > 15 * 2**30  # the plain buffer: two frames
    with pytest.raises(MemoryError) as err:
        FrameReplayBuffer(10**12, shape, "uint8")
    assert "replay.capacity=1000000000000" in str(err.value) and "\n" not in str(err.value)


def test_grid_preset_builds_the_frame_replay():
    from sc2hrl.wiring.agents import build_agent
    from sc2hrl.wiring.envs import build_vector_env
    from tests.test_config import compose_train

    cfg = compose_train("agent=grid", "env=move2beacon", "replay.capacity=100", "env.num_envs=2")
    env = build_vector_env(cfg)
    try:
        replay = build_agent(cfg, env, torch.device("cpu")).policy.replay
    finally:
        env.close()
    assert isinstance(replay, FrameReplayBuffer) and replay.capacity == 100
    assert replay.reuse_window == FrameReplayBuffer.default_window(streams=2, lookback=1)
    assert compose_train("agent=dqn").replay._target_.endswith(".ReplayBuffer")  # frames off by default


def test_frame_replay_marks_expert_transitions_like_the_plain_buffer():
    from sc2hrl.learning.replay import ReplayBuffer

    plain, frames = ReplayBuffer(5, (2,), seed=0), FrameReplayBuffer(5, (2,), obs_dtype="float32", seed=0)
    for buf in (plain, frames):
        buf.add_batch(np.zeros((2, 2)), [0, 1], [0.0, 1.0], np.ones((2, 2)), [False, False])
        assert buf.sample(3).expert is None
        buf.add_batch(np.ones((2, 2)), [1, 1], [2.0, 3.0], np.ones((2, 2)), [False, False], expert=np.array([True, False]))
        buf.add_batch(np.ones((2, 2)), [0, 0], [4.0, 5.0], np.ones((2, 2)), [False, False])  # wraps
    for buf in (plain, frames):
        batch = buf.gather(torch.arange(len(buf)))
        assert batch.reward.tolist() == [1.0, 2.0, 3.0, 4.0, 5.0]
        assert batch.expert.tolist() == [False, True, False, False, False]
    clone = FrameReplayBuffer(5, (2,), obs_dtype="float32", seed=0)
    clone.load_state_dict(frames.state_dict())
    assert torch.equal(clone.gather(torch.arange(5)).expert, frames.gather(torch.arange(5)).expert)


def test_one_transition_at_a_time_carries_its_expert_mark_in_both_buffers():
    """``add(..., expert=)``: the path of n-step transitions (one at a time, per stream)."""
    from sc2hrl.learning.replay import ReplayBuffer

    for buf in (ReplayBuffer(4, (2,), seed=0), FrameReplayBuffer(4, (2,), obs_dtype="float32", seed=0)):
        buf.add(np.zeros(2), 0, 0.0, np.ones(2), False)
        assert buf.expert is None  # nobody marked anything yet
        buf.add(np.ones(2), 1, 1.0, np.ones(2), False, 3, expert=True)
        buf.add(np.ones(2), 0, 2.0, np.ones(2), False, 2, expert=False)
        buf.add(np.ones(2), 1, 3.0, np.ones(2), False)  # unmarked once allocated: the learner's
        batch = buf.gather(torch.arange(4))
        assert batch.reward.tolist() == [0.0, 1.0, 2.0, 3.0]
        assert batch.expert.tolist() == [False, True, False, False]
