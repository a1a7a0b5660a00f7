"""Interval estimates for evaluation results: Wilson intervals for the success rate of one
policy instance, and, across training seeds, the interquartile mean with rliable's stratified
bootstrap interval (Agarwal et al., 2021), which is what rliable exists for."""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Sequence

import numpy as np

Z95 = 1.959963984540054
BOOTSTRAP_REPS = 5000
"""Bootstrap replicates of the interval over seeds."""


def wilson_interval(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (95% by default)."""
    if trials <= 0:
        return (0.0, 1.0)
    p = successes / trials
    denom = 1.0 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * np.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    # exactly 0 (1) with no successes (failures): the rounding of centre - half is not
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    return (low, 1.0 if successes == trials else min(1.0, centre + half))


@contextlib.contextmanager
def seeded_global_rng(seed: int):
    """NumPy's global random state seeded with ``seed`` inside, restored after: rliable's
    stratified bootstrap draws its indices from ``np.random.choice`` and ignores the
    ``random_state`` it is given, so only this makes its intervals the same from run to run."""
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        yield
    finally:
        np.random.set_state(state)


def iqm_interval(
    run_scores: Sequence[float] | np.ndarray, seed: int = 0, reps: int = BOOTSTRAP_REPS
) -> tuple[float, float, float]:
    """The interquartile mean of per-run scores ``(runs,)`` or ``(runs, tasks)`` and its 95%
    stratified bootstrap interval, with rliable (the ``train`` extra)."""
    from rliable import library as rly
    from rliable import metrics

    scores = np.asarray(run_scores, dtype=np.float64)
    if scores.ndim == 1:
        scores = scores[:, None]
    with warnings.catch_warnings(), seeded_global_rng(seed):
        # arch (under rliable) deprecates the RandomState that keeps the interval reproducible
        warnings.filterwarnings("ignore", "random_state is deprecated", FutureWarning)
        point, interval = rly.get_interval_estimates(
            {"x": scores},
            lambda x: np.array([metrics.aggregate_iqm(x)]),
            reps=reps,
            random_state=np.random.RandomState(seed),
        )
    low, high = interval["x"][:, 0]
    return float(point["x"][0]), float(low), float(high)


def mean_interval(
    values: Sequence[float] | np.ndarray, seed: int = 0, reps: int = BOOTSTRAP_REPS
) -> tuple[float | None, float | None, float | None]:
    """The mean of per-episode values and its 95% percentile-bootstrap interval (resampling
    episodes, seeded); ``(None, None, None)`` for no values."""
    values = np.asarray(values, dtype=np.float64).reshape(-1)
    if values.size == 0:
        return None, None, None
    rng = np.random.default_rng(seed)
    means = values[rng.integers(0, values.size, (reps, values.size))].mean(axis=1)
    low, high = np.percentile(means, [2.5, 97.5])
    return float(values.mean()), float(low), float(high)


__all__ = ["iqm_interval", "mean_interval", "seeded_global_rng", "wilson_interval"]
