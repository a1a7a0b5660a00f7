"""Per-tier aggregates of results files: the headline, the mean capture over a method's
(instance, task) scores with a bootstrap interval over seeds and episodes, beside the tasks it
solves and its worst task; rliable's (Agarwal et al., 2021) interquartile mean with its
stratified bootstrap interval and probability of improvement over the scripted law; and the
calibration of the tiers."""

from __future__ import annotations

import warnings
from collections import defaultdict
from typing import Any

import numpy as np

from hunting_env.config.tasks import TIERS
from hunting_env.training.evaluation.stats import BOOTSTRAP_REPS, iqm_interval

LAW = "cooperative"
"""The reference every tier is calibrated and every method compared against."""
EASY_LAW, MEDIUM_BEST, HARD_BEST = 0.90, 0.95, 0.60
"""The calibration rules (docs/benchmark/README.md, "Calibration")."""
SOLVED = 0.90
"""A task counts as solved by a method whose mean capture over its instances reaches it."""


def group(results: list[dict]) -> dict[str, dict[str, list[dict]]]:
    """Results by suite, then by method, in the order first met."""
    table: dict[str, dict[str, list[dict]]] = defaultdict(dict)
    for result in results:
        table[result["suite"]].setdefault(result["method"], []).append(result)
    return table


def capture_matrix(instances: list[dict]) -> np.ndarray:
    """``(instances, tasks)`` capture rates, tasks in the suite's order."""
    names = list(instances[0]["tasks"])
    return np.array([[r["tasks"][t]["capture"] for t in names] for r in instances])


def _iqm_over_episodes(instance: dict, seed: int, reps: int) -> tuple[float, float, float]:
    """One instance's IQM over tasks, its interval from a bootstrap of the episodes within each
    task (stratified by task): a deterministic policy has no seeds to resample."""
    from scipy.stats import trim_mean

    rng = np.random.default_rng(seed)
    outcomes = [
        np.frombuffer(s["outcomes"].encode(), np.uint8) - 48 for s in instance["tasks"].values()
    ]
    rates = np.stack([o[rng.integers(0, o.size, (reps, o.size))].mean(axis=1) for o in outcomes], 1)
    point = float(trim_mean(np.array([o.mean() for o in outcomes]), 0.25))
    low, high = np.percentile(trim_mean(rates, 0.25, axis=1), [2.5, 97.5])
    return point, float(low), float(high)


def episode_outcomes(instance: dict) -> list[np.ndarray]:
    """An instance's per-episode captures (0 or 1), one array per task in the suite's order."""
    return [
        np.frombuffer(s["outcomes"].encode(), np.uint8) - 48 for s in instance["tasks"].values()
    ]


def mean_over_seeds_and_episodes(
    instances: list[dict], seed: int = 0, reps: int = BOOTSTRAP_REPS
) -> tuple[float, float, float]:
    """The headline: the mean capture over a method's (instance, task) scores, and its 95%
    interval from a bootstrap stratified by task that resamples the training seeds and, within
    each resampled instance and task, the episodes. Every task counts, so a failed task moves
    the mean (the IQM trims it away), and a method of one instance still gets the episodes'
    uncertainty."""
    rng = np.random.default_rng(seed)
    outcomes = [episode_outcomes(r) for r in instances]
    # per instance and replicate: the mean over tasks of the episode-resampled task rates
    per_instance = np.stack([
        np.mean([o[rng.integers(0, o.size, (reps, o.size))].mean(axis=1) for o in tasks], axis=0)
        for tasks in outcomes
    ])  # fmt: skip
    picks = rng.integers(0, len(instances), (reps, len(instances)))
    replicates = per_instance[picks, np.arange(reps)[:, None]].mean(axis=1)
    point = float(np.mean([[o.mean() for o in tasks] for tasks in outcomes]))
    low, high = np.percentile(replicates, [2.5, 97.5])
    return point, float(low), float(high)


def method_summary(instances: list[dict], seed: int = 0, reps: int = BOOTSTRAP_REPS) -> dict:
    """A method's row on one suite: IQM capture with its 95% interval (over training seeds with
    rliable's stratified bootstrap when there are several; over episodes for one), the mean
    capture, and the other metrics averaged over instances and tasks."""
    matrix = capture_matrix(instances)
    if len(instances) > 1:
        iqm, low, high = iqm_interval(matrix, seed=seed, reps=reps)
    else:
        iqm, low, high = _iqm_over_episodes(instances[0], seed, reps)

    def mean_of(metric: str) -> float | None:
        values = [
            s[metric] for r in instances for s in r["tasks"].values() if s[metric] is not None
        ]
        return float(np.mean(values)) if values else None

    mean, mean_low, mean_high = mean_over_seeds_and_episodes(instances, seed, reps)
    per_task = dict(zip(instances[0]["tasks"], matrix.mean(axis=0).tolist()))
    worst = min(per_task, key=per_task.get)
    return {
        "instances": len(instances),
        "seeds": [r["instance"]["seed"] for r in instances],
        "mean": mean,
        "mean_low": mean_low,
        "mean_high": mean_high,
        "tasks_solved": sum(rate >= SOLVED for rate in per_task.values()),
        "tasks": len(per_task),
        "worst_task": worst,
        "worst_capture": per_task[worst],
        "iqm": iqm,
        "iqm_low": low,
        "iqm_high": high,
        "per_task": per_task,
        **{m: mean_of(m) for m in ("clean_capture", "hold", "capture_time", "collisions")},
    }


def improvement_over_law(methods: dict[str, list[dict]]) -> dict[str, float]:
    """rliable's probability of improvement of each method over the law: the chance that an
    instance of the method captures more often than an instance of the law on a task drawn at
    random (ties count half)."""
    from rliable import metrics

    if LAW not in methods:
        return {}
    law = capture_matrix(methods[LAW])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return {
            name: float(metrics.probability_of_improvement(capture_matrix(runs), law))
            for name, runs in methods.items()
            if name != LAW
        }


def _task_against_rule(suite: str, task: str, methods: dict[str, list[dict]]) -> dict[str, Any]:
    """One task of a tier on one seed set: the law's capture, the best reference's (the best
    method's mean over its instances), whether some instance is clearly above 0% (the lower end
    of its Wilson interval above 0), and whether the tier's rule holds."""
    means = {
        m: float(np.mean([r["tasks"][task]["capture"] for r in rs])) for m, rs in methods.items()
    }
    tied = sorted(m for m in means if means[m] == max(means.values()))
    best = LAW if LAW in tied else tied[0]  # among equals, the law, else the first by name
    solvable = max(r["tasks"][task]["capture_low"] for rs in methods.values() for r in rs) > 0
    law = means.get(LAW)
    rule = {
        "easy": law is not None and law >= EASY_LAW,
        "medium": law is not None and law < EASY_LAW and means[best] >= MEDIUM_BEST,
        "hard": means[best] < HARD_BEST and solvable,
    }.get(suite, True)
    return {"task": task, "law": law, "best": best, "tied": len(tied) - 1,
            "best_capture": means[best], "solvable": solvable, "meets_rule": rule}  # fmt: skip


def calibration(
    suite: str, methods: dict[str, list[dict]], calibrating: dict[str, list[dict]] | None = None
) -> dict[str, Any]:
    """Each task of a tier against its rule on the test episodes (``methods``' results) and,
    from version 2 on, on the calibration episodes (``calibrating``, the same references played
    from the suite's calibration seed, under ``"calibration"``); a task meets the rule when it
    holds on both, and ``ok`` when every task does. ``references`` names every method counted."""
    names = list(next(iter(methods.values()))[0]["tasks"])
    if calibrating and set(calibrating) != set(methods):
        raise ValueError(
            f"tier {suite!r}: the references on the calibration episodes "
            f"{sorted(calibrating)} are not those on the test episodes {sorted(methods)}; "
            "allowed: every reference played on both"
        )
    rows = []
    for task in names:
        row = _task_against_rule(suite, task, methods)
        if calibrating:
            row["calibration"] = _task_against_rule(suite, task, calibrating)
            row["meets_rule"] = row["meets_rule"] and row["calibration"]["meets_rule"]
        rows.append(row)
    references = sorted(set(methods) | set(calibrating or {}))
    return {"suite": suite, "tier": suite in TIERS, "ok": all(r["meets_rule"] for r in rows),
            "references": references, "tasks": rows}  # fmt: skip


__all__ = [
    "calibration",
    "group",
    "improvement_over_law",
    "mean_over_seeds_and_episodes",
    "method_summary",
]
