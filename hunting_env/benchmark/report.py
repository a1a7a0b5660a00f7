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
from hunting_env.benchmark.results import load_results
from hunting_env.config.tasks import SUITES, TIERS


def _pct(value: float | None) -> str:
    return "–" if value is None else f"{value:.0%}"


def _num(value: float | None, digits: int = 1) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def _interval(row: dict[str, Any], key: str) -> str:
    return f"{_pct(row[key])} [{_pct(row[key + '_low'])}, {_pct(row[key + '_high'])}]"


def suite_section(suite: str, methods: dict[str, list[dict]]) -> tuple[str, dict[str, Any]]:
    """One suite's leaderboard in Markdown, and its figures as data."""
    first = next(iter(methods.values()))[0]
    rows = {name: method_summary(runs) for name, runs in methods.items()}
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
        f"| contacts / episode | P(better than {LAW}) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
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
        )
    tasks = list(first["tasks"])
    lines += ["", "| task | " + " | ".join(ranked) + " |", "|---|" + "---|" * len(ranked)]
    for task in tasks:
        cells = " | ".join(_pct(rows[name]["per_task"][task]) for name in ranked)
        lines.append(f"| {task} | {cells} |")
    return "\n".join(lines) + "\n", {"methods": rows, "improvement_over_law": improvement}


def calibration_table(checks: list[dict[str, Any]]) -> str:
    """The tiers against their rules, task by task."""
    lines = [
        "| tier | task | law | best reference | best capture | some policy clearly above 0% "
        "| meets the rule |",
        "|---|---|---|---|---|---|---|",
    ]
    for check in checks:
        for row in check["tasks"]:
            lines.append(
                f"| {check['suite']} | {row['task']} | {_pct(row['law'])} | {row['best']} | "
                f"{_pct(row['best_capture'])} | {'yes' if row['solvable'] else 'no'} | "
                f"{'yes' if row['meets_rule'] else '**no**'} |"
            )
    return "\n".join(lines) + "\n"


def build_report(paths: list[str | Path], out: Path, figures: bool = True) -> dict[str, Any]:
    """Read and check the results files, write ``leaderboard.md``, ``calibration.md``,
    ``leaderboard.json`` and, with ``figures``, ``profile_<suite>.png`` and
    ``tasks_<suite>.png`` to ``out``; returns what ``leaderboard.json`` holds."""
    from hunting_env.training.runs.atomic import write_text

    if not paths:
        raise ValueError("no results files to rank; allowed: one or more results/*.json")
    suites = group(load_results(paths))
    out.mkdir(parents=True, exist_ok=True)
    order = [s for s in SUITES if s in suites] + [s for s in suites if s not in SUITES]
    sections, data, checks = [], {}, []
    for suite in order:
        text, data[suite] = suite_section(suite, suites[suite])
        sections.append(text)
        if suite in TIERS:
            checks.append(calibration(suite, suites[suite]))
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
