"""Interval estimates for evaluation results: Wilson intervals for success rates, and the
interquartile mean with stratified bootstrap intervals over training seeds (as rliable does)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

Z95 = 1.959963984540054


def wilson_interval(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (95% by default)."""
    if trials <= 0:
        return (0.0, 1.0)
    p = successes / trials
    denom = 1.0 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denom
    half = z * np.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


def iqm(values: Sequence[float]) -> float:
    """Interquartile mean: the mean of the middle 50% (the trimmed mean at 25%, with the
    boundary samples weighted fractionally, so that it is defined for any count)."""
    x = np.sort(np.asarray(values, dtype=np.float64))
    n = x.size
    if n == 0:
        return float("nan")
    lo, hi = 0.25 * n, 0.75 * n
    edges = np.arange(n + 1)
    weights = np.clip(np.minimum(edges[1:], hi) - np.maximum(edges[:-1], lo), 0.0, None)
    return float((weights * x).sum() / weights.sum())


def stratified_bootstrap(
    scores: Sequence[np.ndarray],
    statistic: Callable[[np.ndarray], float] = iqm,
    reps: int = 2000,
    seed: int = 0,
    level: float = 0.95,
) -> tuple[float, float, float]:
    """Point estimate and percentile interval of ``statistic`` over per-run mean scores.

    ``scores[k]`` are run ``k``'s per-episode scores. Each replicate resamples the runs, and the
    episodes within each run, with replacement.
    """
    rng = np.random.default_rng(seed)
    runs = [np.asarray(s, dtype=np.float64) for s in scores]
    point = statistic(np.array([r.mean() for r in runs]))
    replicates = np.empty(reps)
    for k in range(reps):
        chosen = rng.integers(0, len(runs), len(runs))
        means = [runs[j][rng.integers(0, runs[j].size, runs[j].size)].mean() for j in chosen]
        replicates[k] = statistic(np.array(means))
    alpha = (1.0 - level) / 2.0
    low, high = np.quantile(replicates, [alpha, 1.0 - alpha])
    return point, float(low), float(high)
