"""A suite played by one method under the benchmark's protocol: every task's own test seeds and
episode count, the same episodes for every method, one result per instance (training seed); or,
for calibrating a tier, the same count of episodes from the suite's calibration seed."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from hunting_env.config.suites import get_suite, get_task, suite_first_seed, task_config
from hunting_env.observe.observation import fit_policy
from hunting_env.paper.episodes import play
from hunting_env.training.evaluation.stats import wilson_interval

PolicyFactory = Callable[[Any], Any]
"""A task's ``HuntingConfig`` to a batched pursuer policy."""


def _mean_or_none(values: np.ndarray) -> float | None:
    values = values[np.isfinite(values)]
    return float(values.mean()) if values.size else None


def task_scores(
    name: str, make: PolicyFactory, episodes: int | None = None, first_seed: int | None = None
) -> dict[str, Any]:
    """One instance's scores on the task ``name``: each metric of
    ``hunting_env.config.tasks.METRICS``, the capture rate's Wilson interval, and the
    per-episode captures as a string of ``0`` and ``1`` (for intervals over episodes).

    ``episodes`` plays fewer (or more) episodes than the task's own, for quick checks; a
    results file records how many were played. ``first_seed`` seeds the episodes from another
    seed than the task's test seed (a suite's calibration seed); ``test_seed`` records it."""
    spec = get_task(name)
    seed = spec.test_seed if first_seed is None else first_seed
    count = spec.episodes if episodes is None or spec.episodes == 1 else episodes
    base = task_config(name)
    cfg, policy = fit_policy(make(base), base)
    started = time.perf_counter()
    from hunting_env.training.runs.resolve import task_prey  # loads torch only where needed

    scores = play(cfg, policy, count, seed=seed, prey_policy=task_prey(spec, cfg))
    captured = scores.success.astype(bool)
    low, high = wilson_interval(int(captured.sum()), captured.size)
    return {
        "episodes": int(captured.size),
        "test_seed": seed,
        "capture": float(captured.mean()),
        "capture_low": low,
        "capture_high": high,
        "clean_capture": float(scores.clean_success.mean()),
        "hold": _mean_or_none(scores.hold),
        "capture_time": _mean_or_none(scores.capture_time),
        "collisions": float(scores.collisions.mean()),
        "outcomes": "".join("1" if c else "0" for c in captured),
        "seconds": round(time.perf_counter() - started, 3),
    }


def play_suite(
    suite: str,
    make: PolicyFactory,
    episodes: int | None = None,
    progress: bool = False,
    version: int | None = None,
    seeds: str = "test",
) -> dict[str, dict[str, Any]]:
    """Every task of ``suite`` (at ``version``, the current one by default) played by one
    policy instance on the ``seeds`` of :data:`SEED_SETS`: task name to its scores."""
    first_seed = suite_first_seed(suite, version, seeds)
    names = get_suite(suite, version).tasks
    try:
        from tqdm import tqdm
    except ImportError:
        progress = False
    if not progress:
        return {name: task_scores(name, make, episodes, first_seed) for name in names}
    # as a context, the bar is cleared before an error is reported, not left half drawn
    with tqdm(names, desc=suite, unit="task", leave=False) as bar:
        return {name: task_scores(name, make, episodes, first_seed) for name in bar}


__all__ = ["play_suite", "task_scores"]
