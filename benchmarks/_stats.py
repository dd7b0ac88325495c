"""Aggregate scores over seeds as Agarwal et al. (2021) recommend: IQM and mean with 95% bootstrap
confidence intervals, the probability of improvement, performance profiles.

rliable (the paper's package) is the tool for this, but its last release (1.2.0) does not run here: it
pins ``arch < 8``, whose 7.x releases fail to import under pandas 3 (a changed ``deprecate_kwarg``), and
``arch >= 8`` changed the bootstrap API rliable calls. The statistics are small, so they are written out
here on scipy's ``stats.bootstrap`` (percentile intervals; with one task the stratified bootstrap is the
plain bootstrap over runs). Swap in rliable in this one module when it installs again.
"""

from __future__ import annotations

import numpy as np
from scipy import stats


def iqm(x) -> float:
    """Interquartile mean: the mean of the middle 50% of the scores (scipy's 25% trimmed mean)."""
    return float(stats.trim_mean(np.asarray(x, float), 0.25))


def interval(x, statistic=np.mean, reps: int = 5000, seed: int = 0) -> tuple[float, float, float]:
    """(point, low, high): ``statistic`` of the scores ``x`` and its 95% percentile-bootstrap interval."""
    x = np.asarray(x, float)
    point = float(statistic(x))
    if len(x) < 2 or np.all(x == x[0]):
        return point, point, point
    res = stats.bootstrap((x,), statistic, n_resamples=reps, confidence_level=0.95, method="percentile",
                          random_state=np.random.default_rng(seed), vectorized=False)
    return point, float(res.confidence_interval.low), float(res.confidence_interval.high)


def prob_improvement(x, y) -> float:
    """P(X > Y) + P(X = Y) / 2 for a run of X against a run of Y (the Mann-Whitney statistic / n m)."""
    x, y = np.asarray(x, float)[:, None], np.asarray(y, float)[None, :]
    return float(((x > y) + 0.5 * (x == y)).mean())


def prob_improvement_interval(x, y, reps: int = 5000, seed: int = 0) -> tuple[float, float, float]:
    """The probability of improvement and its 95% bootstrap interval (both sets resampled)."""
    rng = np.random.default_rng(seed)
    x, y = np.asarray(x, float), np.asarray(y, float)
    draws = [prob_improvement(rng.choice(x, len(x)), rng.choice(y, len(y))) for _ in range(reps)]
    return prob_improvement(x, y), float(np.percentile(draws, 2.5)), float(np.percentile(draws, 97.5))


def ratio_of_means_interval(x, y, reps: int = 5000, seed: int = 0) -> tuple[float, float, float]:
    """mean(x) / mean(y) and its 95% bootstrap interval (both sets resampled)."""
    rng = np.random.default_rng(seed)
    x, y = np.asarray(x, float), np.asarray(y, float)
    draws = [rng.choice(x, len(x)).mean() / rng.choice(y, len(y)).mean() for _ in range(reps)]
    return float(x.mean() / y.mean()), float(np.percentile(draws, 2.5)), float(np.percentile(draws, 97.5))


def profile(x, taus) -> np.ndarray:
    """Performance profile: the fraction of runs scoring above each threshold of ``taus``."""
    x = np.asarray(x, float)
    return np.array([(x > t).mean() for t in np.asarray(taus, float)])


def profile_interval(x, taus, reps: int = 2000, seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The performance profile of ``x`` over ``taus`` and its pointwise 95% bootstrap band (runs resampled)."""
    rng = np.random.default_rng(seed)
    x, taus = np.asarray(x, float), np.asarray(taus, float)
    draws = np.array([profile(rng.choice(x, len(x)), taus) for _ in range(reps)])
    return profile(x, taus), np.percentile(draws, 2.5, axis=0), np.percentile(draws, 97.5, axis=0)
