"""The benchmark's results files: one JSON file per (method, training seed) and suite, its
schema (:data:`SCHEMA`, JSON Schema 2020-12, checked with ``jsonschema``), and reading a set
of them for one leaderboard, which refuses results of different suite versions."""

from __future__ import annotations

import datetime
import json
from pathlib import Path
from typing import Any

from hunting_env.config.suites import get_suite_tasks, suite_hash
from hunting_env.config.tasks import METRICS, SUITES, TASKS

SCHEMA_VERSION = 1
_RATE = {"type": "number", "minimum": 0, "maximum": 1}
_OPTIONAL = {"type": ["number", "null"], "minimum": 0}
TASK_SCHEMA: dict[str, Any] = {
    "type": "object",
    "required": ["episodes", "test_seed", *METRICS, "capture_low", "capture_high", "outcomes"],
    "properties": {
        "episodes": {"type": "integer", "minimum": 1},
        "test_seed": {"type": "integer", "minimum": 0},
        "capture": _RATE,
        "capture_low": _RATE,
        "capture_high": _RATE,
        "clean_capture": _RATE,
        "hold": {"type": ["number", "null"], "minimum": 0, "maximum": 1},
        "capture_time": _OPTIONAL,
        "collisions": {"type": "number", "minimum": 0},
        "outcomes": {"type": "string", "pattern": "^[01]+$"},
        "seconds": {"type": "number", "minimum": 0},
    },
}
SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "hunting-env benchmark result: one method instance on one suite",
    "type": "object",
    "required": [
        "schema_version",
        "package_version",
        "suite",
        "suite_version",
        "suite_hash",
        "method",
        "instance",
        "full_protocol",
        "tasks",
    ],  # fmt: skip
    "properties": {
        "schema_version": {"const": SCHEMA_VERSION},
        "package_version": {"type": "string"},
        "suite": {"type": "string"},
        "suite_version": {"type": "integer", "minimum": 1},
        "suite_hash": {"type": "string", "pattern": "^[0-9a-f]{16}$"},
        "method": {"type": "string", "pattern": "^[A-Za-z0-9_.+-]+$"},
        "instance": {
            "type": "object",
            "required": ["seed"],
            "properties": {"seed": {"type": ["integer", "null"]}, "run": {"type": "string"}},
        },
        "full_protocol": {"type": "boolean"},
        "created": {"type": "string"},
        "tasks": {"type": "object", "minProperties": 1, "additionalProperties": TASK_SCHEMA},
    },
}
"""What a results file holds. ``full_protocol`` is false when fewer episodes than the tasks'
own were played (a quick check); a leaderboard takes full-protocol results only."""


class ResultsError(ValueError):
    """A results file that does not validate, or results that cannot share a leaderboard."""


def make_result(
    suite: str, method: str, tasks: dict[str, dict], seed: int | None, run: str | None = None
) -> dict[str, Any]:
    """A results document for one instance of ``method`` on ``suite``, validated."""
    from hunting_env import __version__

    full = all(tasks[name]["episodes"] >= TASKS[name].episodes for name in get_suite_tasks(suite))
    result = {
        "schema_version": SCHEMA_VERSION,
        "package_version": __version__,
        "suite": suite,
        "suite_version": SUITES[suite].version,
        "suite_hash": suite_hash(suite),
        "method": method,
        "instance": {"seed": seed, **({"run": run} if run else {})},
        "full_protocol": full,
        "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "tasks": tasks,
    }
    validate(result)
    return result


def validate(result: Any, source: str = "result") -> None:
    """Check ``result`` against :data:`SCHEMA` and its tasks against its suite's list; a
    :class:`ResultsError` names what is wrong."""
    try:
        import jsonschema
    except ImportError:  # pragma: no cover - the train extra has it
        raise ResultsError(
            "validating results needs jsonschema: pip install 'hunting-env[train]'"
        ) from None
    errors = sorted(jsonschema.Draft202012Validator(SCHEMA).iter_errors(result), key=str)
    if errors:
        where = "/".join(map(str, errors[0].absolute_path)) or "(top level)"
        raise ResultsError(f"{source}: {where}: {errors[0].message}")
    if result["suite"] in SUITES and result["suite_version"] == SUITES[result["suite"]].version:
        expected = set(get_suite_tasks(result["suite"]))
        if set(result["tasks"]) != expected:
            raise ResultsError(
                f"{source}: the tasks {sorted(result['tasks'])} are not suite "
                f"{result['suite']!r}'s {sorted(expected)}"
            )
    for name, scores in result["tasks"].items():
        if len(scores["outcomes"]) != scores["episodes"]:
            raise ResultsError(f"{source}: tasks/{name}: outcomes do not match episodes")


def write_result(result: dict[str, Any], path: Path) -> Path:
    """Write a validated results document as JSON."""
    from hunting_env.training.runs.atomic import write_text

    validate(result, str(path))
    write_text(path, json.dumps(result, indent=1) + "\n")
    return path


def load_results(paths: list[str | Path]) -> list[dict[str, Any]]:
    """Results files, validated; refuses files of one suite with different versions or
    hashes, a repeated (method, seed), and quick-check (reduced) results."""
    results, seen, versions = [], set(), {}
    for path in map(Path, paths):
        try:
            result = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise ResultsError(f"{path}: not a readable JSON file ({exc})") from None
        validate(result, str(path))
        if not result["full_protocol"]:
            raise ResultsError(f"{path}: played fewer episodes than the protocol's")
        key = (result["suite"], result["method"], result["instance"]["seed"])
        if key in seen:
            raise ResultsError(f"{path}: a second result for suite/method/seed {key}")
        seen.add(key)
        version = (result["suite_version"], result["suite_hash"])
        first = versions.setdefault(result["suite"], (version, path))
        if first[0] != version:
            raise ResultsError(
                f"{path}: suite {result['suite']!r} version {version[0]} (hash {version[1]}) "
                f"differs from {first[1]}'s version {first[0][0]} (hash {first[0][1]}): "
                "results of different suite versions are never compared"
            )
        results.append(result)
    return results


__all__ = ["SCHEMA", "ResultsError", "load_results", "make_result", "validate", "write_result"]
