"""What an evaluation makes of a policy's episodes: its row of the table with interval
estimates (``summarise``), the policies it plays by name or run folder, and the configuration
changes given on its command line. Shared by ``evaluate`` and ``crossplay``."""

from __future__ import annotations

import glob

import numpy as np

from hunting_env.baselines import make_policy, policy_factory
from hunting_env.baselines.registry import policy_name, policy_target
from hunting_env.paper.episodes import EpisodeScores
from hunting_env.training.evaluation.stats import iqm_interval, mean_interval, wilson_interval


def summarise(policy: str, scenario: str, runs: list[EpisodeScores]) -> dict:
    """One table row from the scores of one or more instances (training seeds) of a policy.

    One instance: the success rate with its Wilson interval, and the mean hold over captured
    episodes. Several: the interquartile mean over instances of each instance's rate, with
    rliable's stratified bootstrap interval, for both.
    """
    success = [r.success for r in runs]
    holds = [r.hold[np.isfinite(r.hold)] for r in runs]
    rate, low, high, per_run = rate_interval(success)
    clean, clean_low, clean_high, _ = rate_interval([r.clean_success for r in runs])
    if len(runs) == 1:
        hold = float(holds[0].mean()) if holds[0].size else None
        hold_low = hold_high = None
    else:
        run_holds = [float(h.mean()) if h.size else 0.0 for h in holds]
        hold, hold_low, hold_high = iqm_interval(run_holds)
    times = np.concatenate([r.capture_time for r in runs])
    times = times[np.isfinite(times)]
    # episodes of every instance pooled: the mean and its bootstrap interval
    _, time_low, time_high = mean_interval(times)
    collisions, collisions_low, collisions_high = mean_interval(
        np.concatenate([r.collisions for r in runs])
    )
    return {
        "policy": policy,
        "scenario": scenario,
        "instances": len(runs),
        "episodes": int(sum(s.size for s in success)),
        "success": rate,
        "success_low": low,
        "success_high": high,
        "success_per_instance": per_run,
        "clean_success": clean,
        "clean_success_low": clean_low,
        "clean_success_high": clean_high,
        "hold": hold,
        "hold_low": hold_low,
        "hold_high": hold_high,
        "capture_time": float(times.mean()) if times.size else None,
        "formation_error": float(np.mean([r.formation_error.mean() for r in runs])),
        "final_error": float(np.mean([r.final_error.mean() for r in runs])),
        "effort": float(np.mean([r.effort.mean() for r in runs])),
        "collisions": collisions,
        "collisions_low": collisions_low,
        "collisions_high": collisions_high,
        "capture_time_low": time_low,
        "capture_time_high": time_high,
    }


def rate_interval(outcomes: list[np.ndarray]) -> tuple[float, float, float, list[float]]:
    """A rate over episodes with its 95% interval, and each instance's rate: Wilson's for one
    instance, else the IQM over instances with rliable's stratified bootstrap."""
    per_run = [float(o.mean()) for o in outcomes]
    if len(outcomes) == 1:
        low, high = wilson_interval(int(outcomes[0].sum()), outcomes[0].size)
        return per_run[0], low, high, per_run
    rate, low, high = iqm_interval(per_run)
    return rate, low, high, per_run


def _refuse_a_second(name: str, spec: str, table: dict[str, list]) -> None:
    """Two policies of one name would be reported as one, the last overwriting the first."""
    if name in table:
        raise ValueError(f"{spec!r}: the name {name!r} is given twice; allowed: one policy a name")


def load_policies(scripted: list[str], learned: list[str]) -> dict[str, list]:
    """Policy name to instance factories ``config -> policy`` (several for learned globs; a
    learned name given again adds its runs, as the shipped ``ppo`` and more of its seeds).

    ``scripted`` names are those of ``hunting_env.baselines.POLICIES`` or ``module:callable``
    factories."""
    table: dict[str, list] = {}
    for spec in scripted:
        name, target = policy_name(spec), policy_target(spec)
        if not name or not target:
            raise ValueError(
                f"--policy {spec!r}: expected NAME, MODULE:CALLABLE or NAME=MODULE:CALLABLE"
            )
        policy_factory(target)  # an unknown name fails here, before any episode is played
        _refuse_a_second(name, spec, table)
        table[name] = [lambda cfg, target=target: make_policy(target, cfg)]
    for spec in learned:
        name, sep, pattern = spec.partition("=")
        if not sep or not name or not pattern:
            raise ValueError(f"--learned {spec!r}: expected NAME=GLOB of training-run folders")
        runs_key = name + "@runs"  # the run folders of the name's instances, in their order
        if runs_key not in table:  # a second glob of one learned name adds its runs
            _refuse_a_second(name, spec, table)
        paths = sorted(glob.glob(pattern))
        if not paths:
            raise ValueError(f"--learned {spec!r}: no training run matches {pattern!r}")
        again = sorted(set(paths) & set(table.get(runs_key, [])))
        if again:
            raise ValueError(f"--learned {spec!r}: run {again[0]} of {name!r} is given twice")
        from hunting_env.training.runs.policy import load_run

        instances = [load_run(path) for path in paths]
        table.setdefault(name, []).extend(lambda cfg, p=p: p for p in instances)
        table.setdefault(runs_key, []).extend(paths)
    return table
