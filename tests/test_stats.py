"""benchmarks/_stats.py: the aggregate statistics over seeds."""

import sys

import numpy as np
import pytest

from tests.conftest import ROOT

sys.path.insert(0, str(ROOT / "benchmarks"))
import _stats  # noqa: E402


def test_iqm_is_the_mean_of_the_middle_half():
    assert _stats.iqm([1, 2, 3, 4, 100, -50, 5, 6]) == pytest.approx(np.mean([2, 3, 4, 5]))


def test_probability_of_improvement_counts_pairs_and_half_ties():
    assert _stats.prob_improvement([3, 5], [1, 3]) == pytest.approx((1 + 0.5 + 1 + 1) / 4)
    point, low, high = _stats.prob_improvement_interval([3, 5, 7], [1, 2, 3])
    assert low <= point <= high <= 1.0


def test_intervals_hold_their_point_and_shrink_with_more_runs():
    rng = np.random.default_rng(0)
    few, many = rng.normal(10, 2, 5), rng.normal(10, 2, 200)
    for x in (few, many):
        point, low, high = _stats.interval(x)
        assert low <= point <= high
    assert np.subtract(*_stats.interval(many)[2:0:-1]) < np.subtract(*_stats.interval(few)[2:0:-1])
    r, lo, hi = _stats.ratio_of_means_interval([30, 29, 31], [10, 9, 11])
    assert r == pytest.approx(3.0) and lo < 3.0 < hi
    assert _stats.profile([1, 2, 3], [0, 2, 5]).tolist() == [1.0, 1 / 3, 0.0]


def test_the_profile_band_holds_the_profile_and_narrows_with_more_runs():
    rng = np.random.default_rng(1)
    taus = np.linspace(0, 20, 21)
    widths = []
    for x in (rng.normal(10, 3, 5), rng.normal(10, 3, 200)):
        curve, low, high = _stats.profile_interval(x, taus)
        assert np.array_equal(curve, _stats.profile(x, taus))
        assert (low <= curve).all() and (curve <= high).all()
        widths.append((high - low).mean())
    assert widths[1] < widths[0]
    curve, low, high = _stats.profile_interval([5.0, 5.0], [0.0, 6.0])  # one value: no spread
    assert curve.tolist() == low.tolist() == high.tolist() == [1.0, 0.0]
