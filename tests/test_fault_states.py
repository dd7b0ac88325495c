"""The report's fault states on hand-made army tracks, and counted on a trained run."""

from sc2hrl.loops.fault_states import action_concentration, classify, count_fault_states
from tests.conftest import TINY, run_entry

BOX = (3.0, 3.0, 61.0, 45.0)  # the playable rectangle's edges at screen 64


def test_a_walk_across_the_map_is_no_fault():
    track = [(5.0 + 3 * t, 20.0) for t in range(18)]
    assert classify(track, [0.0] * 18, BOX) == set()


def test_edge_stuck_and_oscillation_each_need_min_run_steps():
    edge = [(4.0, 20.0 + (t % 2) * 0.5) for t in range(12)]  # pressed against the left edge
    assert classify(edge, [0.0] * 12, BOX) == {"edge"}
    assert classify(edge[:9], [0.0] * 9, BOX) == set()  # 9 < min_run
    stuck = [(30.0, 20.0)] * 12
    assert classify(stuck, [0.0] * 12, BOX) == {"stuck"}
    assert classify(stuck, [0.0, 1.0] * 6, BOX) == set()  # standing on a beacon that keeps paying is no fault
    osc = [(30.0 + 4 * (t % 2), 20.0) for t in range(13)]  # A, B, A, B, ...
    assert classify(osc, [0.0] * 13, BOX) == {"oscillation"}
    gap = osc[:7] + [None] + osc[8:]  # no army on screen breaks a run
    assert classify(gap, [0.0] * 13, BOX, min_run=8) == set()


def test_count_fault_states_on_a_trained_run(tmp_path):
    run = tmp_path / "run"
    run_entry("train.py", "agent=compass", "env=move2beacon", *TINY, "train.episodes=2", f"hydra.run.dir={run}")
    counts = count_fault_states(run, episodes=3, num_envs=3, checkpoint="latest")
    assert counts["episodes"] == 3
    assert set(counts) == {"edge", "stuck", "oscillation", "any", "episodes", "top_action_share", "distinct_actions"}
    assert 0 < counts["top_action_share"] <= 1 and 1 <= counts["distinct_actions"] <= 8
    assert 0 <= counts["any"] <= 3 and counts["any"] >= max(counts["edge"], counts["stuck"], counts["oscillation"])


def test_action_concentration():
    assert action_concentration([2, 2, 2, 2]) == (1.0, 1)
    assert action_concentration([0, 1, 2, 3]) == (0.25, 4)
    assert action_concentration([1, 1, 3]) == (2 / 3, 2)


def test_per_unit_tracks_are_split_by_unit():
    """Per unit the track alternates between the units in turn: one unit going back and forth and the
    other standing still are two faults; two units walking across the map, none."""
    from sc2hrl.loops.fault_states import classify_units

    a = [(30.0 + 4 * (j % 2), 20.0) for j in range(12)]  # unit A, at its own turns: A, B, A, B, ...
    b = [(10.0, 30.0)] * 12  # unit B stands still
    track = [p for pair in zip(a, b) for p in pair]
    assert classify_units(track, [0.0] * 24, [2] * 24, BOX) == {"oscillation", "stuck"}
    assert classify_units(track, [0.0, 1.0] * 12, [2] * 24, BOX) == {"oscillation"}  # B's turns pay: no stuck
    walk = [p for j in range(12) for p in ((5.0 + 3 * j, 20.0), (5.0 + 3 * j, 30.0))]
    assert classify_units(walk, [0.0] * 24, [2] * 24, BOX) == set()
    assert classify(track, [0.0] * 24, BOX) == set()  # classified whole, neither fault is seen
