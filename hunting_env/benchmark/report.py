"""The leaderboard from results files (``hunting-env benchmark --report FILES``): per suite, a
table of every method with rliable's interval estimates, the per-task captures, the
calibration of the tiers, and the figures."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from hunting_env.benchmark.aggregate import (
    LAW,
    calibration,
    group,
    improvement_over_law,
    method_summary,
)
from hunting_env.benchmark.results import load_results, seed_set
from hunting_env.config.tasks import SUITES, TIERS


def _pct(value: float | None) -> str:
    return "–" if value is None else f"{value:.0%}"


def _num(value: float | None, digits: int = 1) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def _interval(row: dict[str, Any], key: str) -> str:
    return f"{_pct(row[key])} [{_pct(row[key + '_low'])}, {_pct(row[key + '_high'])}]"


def suite_section(
    suite: str, methods: dict[str, list[dict]], worst_cases: dict[str, dict] | None = None
) -> tuple[str, dict[str, Any]]:
    """One suite's leaderboard in Markdown, and its figures as data; with ``worst_cases``
    (``benchmark.worst_case.load_worst_cases``), a column of each method's worst case."""
    first = next(iter(methods.values()))[0]
    rows = {name: method_summary(runs) for name, runs in methods.items()}
    if worst_cases is not None:
        for name, row in rows.items():
            row["worst_case"] = worst_cases.get(name)
    improvement = improvement_over_law(methods)
    # by the mean over (seed, task), ties broken by the tasks solved, then the worst task
    ranked = sorted(
        rows,
        key=lambda n: (-rows[n]["mean"], -rows[n]["tasks_solved"], -rows[n]["worst_capture"]),
    )
    lines = [
        f"## {suite} (version {first['suite_version']}, hash `{first['suite_hash']}`)",
        "",
        SUITES[suite].summary + "." if suite in SUITES else "",
        "",
        f"| method | instances (seeds) | capture, mean [95% CI] | tasks solved (≥ 90%) "
        f"| worst task | IQM [95% CI] | clean capture | hold | capture time (s) "
        f"| contacts / episode | P(better than {LAW}) |" + (" worst case |" if worst_cases else ""),
        "|---|---|---|---|---|---|---|---|---|---|---|" + ("---|" if worst_cases else ""),
    ]
    for name in ranked:
        row = rows[name]
        seeds = ", ".join("–" if s is None else str(s) for s in row["seeds"])
        lines.append(
            f"| {name} | {row['instances']} ({seeds}) | {_interval(row, 'mean')} | "
            f"{row['tasks_solved']} of {row['tasks']} | {row['worst_task']} "
            f"{_pct(row['worst_capture'])} | {_interval(row, 'iqm')} | "
            f"{_pct(row['clean_capture'])} | {_pct(row['hold'])} | {_num(row['capture_time'])} | "
            f"{_num(row['collisions'], 2)} | {_num(improvement.get(name), 2)} |"
            + (f" {_worst_case(row['worst_case'], row['instances'])} |" if worst_cases else "")
        )
    tasks = list(first["tasks"])
    lines += ["", "| task | " + " | ".join(ranked) + " |", "|---|" + "---|" * len(ranked)]
    for task in tasks:
        cells = " | ".join(_pct(rows[name]["per_task"][task]) for name in ranked)
        lines.append(f"| {task} | {cells} |")
    return "\n".join(lines) + "\n", {"methods": rows, "improvement_over_law": improvement}


def _worst_case(measured: dict | None, instances: int) -> str:
    """The worst capture against the protocol's best responses, and each prey's; for a method
    of several instances, the one team measured is named (the others are not measured)."""
    if measured is None:
        return "not measured"
    each = ", ".join(_pct(c) for c in measured["best_responses"])
    alone = f", {measured['team']} alone" if instances > 1 else ""
    return f"{_pct(measured['worst'])} ({each}){alone}"


def calibration_table(checks: list[dict[str, Any]]) -> str:
    """The tiers against their rules, task by task: on the calibration and the test episodes
    where a tier has both (version 2 on), on the test episodes alone before; then the
    references each tier counts."""
    both = any("calibration" in row for check in checks for row in check["tasks"])
    if both:
        lines = [
            "| tier | task | law, calibration / test | best reference, calibration / test "
            "| best capture, calibration / test | some policy clearly above 0% "
            "| meets the rule on both |",
            "|---|---|---|---|---|---|---|",
        ]
    else:
        lines = [
            "| tier | task | law | best reference | best capture | some policy clearly above 0% "
            "| meets the rule |",
            "|---|---|---|---|---|---|---|",
        ]
    for check in checks:
        for row in check["tasks"]:
            sets = [row["calibration"], row] if "calibration" in row else [row]
            law = " / ".join(_pct(r["law"]) for r in sets)
            best = " / ".join(
                r["best"] + (f" (+{r['tied']})" if r.get("tied") else "") for r in sets
            )
            capture = " / ".join(_pct(r["best_capture"]) for r in sets)
            solvable = all(r["solvable"] for r in sets)
            lines.append(
                f"| {check['suite']} | {row['task']} | {law} | {best} | {capture} | "
                f"{'yes' if solvable else 'no'} | {'yes' if row['meets_rule'] else '**no**'} |"
            )
    lines += [
        "",
        "(+k): k more references capture as much (the law is named when it is among them).",
        "",
    ]
    for check in checks:
        names = ", ".join(f"`{name}`" for name in check["references"])
        lines.append(f"- {check['suite']}: {len(check['references'])} references, {names}")
    return "\n".join(lines) + "\n"


def build_report(
    paths: list[str | Path], out: Path, figures: bool = True, worst_case: str | Path | None = None
) -> dict[str, Any]:
    """Read and check the results files, write ``leaderboard.md``, ``calibration.md``,
    ``leaderboard.json`` and, with ``figures``, ``profile_<suite>.png`` and
    ``tasks_<suite>.png`` to ``out``; returns what ``leaderboard.json`` holds. ``worst_case``
    names a worst-case file (``benchmark.worst_case``), whose column the tiers of version 2 on
    show."""
    from hunting_env.training.runs.atomic import write_text

    if not paths:
        raise ValueError("no results files to rank; allowed: one or more results/*.json")
    results = load_results(paths)
    worst_cases = None
    if worst_case is not None:
        from hunting_env.benchmark.worst_case import load_worst_cases

        worst_cases = load_worst_cases(worst_case)
    suites = group([r for r in results if seed_set(r) == "test"])
    calibrating = group([r for r in results if seed_set(r) == "calibration"])
    if set(calibrating) - set(suites):
        missing = sorted(set(calibrating) - set(suites))
        raise ValueError(f"calibration results of {missing} without their test results")
    out.mkdir(parents=True, exist_ok=True)
    order = [s for s in SUITES if s in suites] + [s for s in suites if s not in SUITES]
    sections, data, checks = [], {}, []
    for suite in order:
        calibrated = suite in TIERS and calibrating.get(suite)
        text, data[suite] = suite_section(suite, suites[suite], worst_cases if calibrated else None)
        sections.append(text)
        if suite in TIERS:
            checks.append(calibration(suite, suites[suite], calibrating.get(suite)))
        if figures:
            from hunting_env.benchmark.plots import performance_profile, task_bars

            performance_profile(suite, suites[suite], out / f"profile_{suite}.png")
            task_bars(suite, suites[suite], out / f"tasks_{suite}.png")
            sections.append(f"![{suite}](profile_{suite}.png) ![{suite}](tasks_{suite}.png)\n")
    write_text(out / "leaderboard.md", "# Leaderboard\n\n" + "\n".join(sections))
    write_text(out / "calibration.md", "# Calibration of the tiers\n\n" + calibration_table(checks))
    document = {"suites": data, "calibration": checks}
    write_text(out / "leaderboard.json", json.dumps(document, indent=1) + "\n")
    return document


__all__ = ["build_report", "calibration_table", "suite_section"]
