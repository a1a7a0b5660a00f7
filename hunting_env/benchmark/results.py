"""The benchmark's results files: one JSON file per (method, training seed) and suite, its
schema (:data:`SCHEMA`, JSON Schema 2020-12, checked with ``jsonschema``), and reading a set
of them for one leaderboard, which refuses results of different suite versions."""

from __future__ import annotations

import datetime
import json
import math
import re
from pathlib import Path
from typing import Any

from hunting_env.config.suites import get_suite, suite_first_seed, suite_hash
from hunting_env.config.tasks import METRICS, SEED_SETS, SUITE_VERSIONS, TASKS

SCHEMA_VERSION = 1
METHOD_PATTERN = "^[A-Za-z0-9_.+-]+$"
"""What a method's name may hold: it names its results file."""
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
        "outcomes": {"type": "string", "pattern": "^[01]+$"},  # and no newline (validate)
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
        "method": {"type": "string", "pattern": METHOD_PATTERN},
        "instance": {
            "type": "object",
            "required": ["seed"],
            "properties": {"seed": {"type": ["integer", "null"]}, "run": {"type": "string"}},
        },
        "full_protocol": {"type": "boolean"},
        "seeds": {"enum": list(SEED_SETS)},
        "created": {"type": "string"},
        "tasks": {"type": "object", "minProperties": 1, "additionalProperties": TASK_SCHEMA},
    },
}
"""What a results file holds. ``full_protocol`` is false when fewer episodes than the tasks'
own were played (a quick check); a leaderboard takes full-protocol results only. ``seeds`` is
``"calibration"`` for episodes from the suite's calibration seed, which only the calibration of
the tiers reads; without it (the files of version 1) the episodes are the test episodes."""


class ResultsError(ValueError):
    """A results file that does not validate, or results that cannot share a leaderboard."""


def make_result(
    suite: str,
    method: str,
    tasks: dict[str, dict],
    seed: int | None,
    run: str | None = None,
    version: int | None = None,
    seeds: str = "test",
) -> dict[str, Any]:
    """A results document for one instance of ``method`` on ``suite`` at ``version`` (the
    current one by default), played on ``seeds`` (``config.tasks.SEED_SETS``), validated."""
    from hunting_env import __version__

    spec = get_suite(suite, version)
    full = all(tasks[name]["episodes"] >= TASKS[name].episodes for name in spec.tasks)
    result = {
        "schema_version": SCHEMA_VERSION,
        "package_version": __version__,
        "suite": suite,
        "suite_version": spec.version,
        "suite_hash": suite_hash(suite, spec.version),
        "method": method,
        "instance": {"seed": seed, **({"run": run} if run else {})},
        "full_protocol": full,
        "seeds": seeds,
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
    _check_numbers_are_finite(result, source)
    spec = SUITE_VERSIONS.get(result["suite"], {}).get(result["suite_version"])
    if spec is None:  # a suite or version this package does not define: checked as numbers
        for name, scores in result["tasks"].items():
            _check_task(scores, f"{source}: tasks/{name}")
        return
    if set(result["tasks"]) != set(spec.tasks):
        raise ResultsError(
            f"{source}: the tasks {sorted(result['tasks'])} are not suite "
            f"{result['suite']!r} version {spec.version}'s {sorted(spec.tasks)}"
        )
    expected_hash = suite_hash(result["suite"], spec.version)
    if result["suite_hash"] != expected_hash:
        raise ResultsError(
            f"{source}: suite_hash {result['suite_hash']} is not suite {result['suite']!r} "
            f"version {spec.version}'s {expected_hash}"
        )
    try:
        calibration_seed = suite_first_seed(result["suite"], spec.version, seed_set(result))
    except ValueError as exc:
        raise ResultsError(f"{source}: {exc}") from None
    for name, scores in result["tasks"].items():
        _check_task(scores, f"{source}: tasks/{name}")
        first = TASKS[name].test_seed if calibration_seed is None else calibration_seed
        if result["full_protocol"] and (
            scores["episodes"] < TASKS[name].episodes or scores["test_seed"] != first
        ):
            raise ResultsError(
                f"{source}: tasks/{name}: full_protocol with {scores['episodes']} episodes "
                f"from seed {scores['test_seed']}; the protocol plays {TASKS[name].episodes} "
                f"from seed {first}"
            )


def _check_numbers_are_finite(value: Any, where: str) -> None:
    """No NaN or infinity anywhere (Python's ``json`` reads them; JSON has neither)."""
    if isinstance(value, float) and not math.isfinite(value):
        raise ResultsError(f"{where}: {value} is not a finite number")
    items = (
        value.items()
        if isinstance(value, dict)
        else enumerate(value)
        if isinstance(value, list)
        else ()
    )
    for key, item in items:
        _check_numbers_are_finite(item, f"{where}/{key}")


def _check_task(scores: dict[str, Any], where: str) -> None:
    """A task's numbers agree with each other: its outcomes are its episodes, its capture is
    their mean, its interval holds it."""
    outcomes = scores["outcomes"]
    if not re.fullmatch(r"[01]+", outcomes):  # the schema's $ would let a newline through
        raise ResultsError(f"{where}: outcomes {outcomes!r}; allowed: only 0 and 1")
    if len(outcomes) != scores["episodes"]:
        raise ResultsError(f"{where}: outcomes do not match episodes")
    mean = outcomes.count("1") / len(outcomes)
    if abs(scores["capture"] - mean) > 1e-9:
        raise ResultsError(f"{where}: capture {scores['capture']} is not its outcomes' mean {mean}")
    if not scores["capture_low"] <= scores["capture"] <= scores["capture_high"]:
        raise ResultsError(
            f"{where}: capture_low {scores['capture_low']} <= capture {scores['capture']} <= "
            f"capture_high {scores['capture_high']} does not hold"
        )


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
        key = (result["suite"], seed_set(result), result["method"], result["instance"]["seed"])
        if key in seen:
            raise ResultsError(f"{path}: a second result for suite/seeds/method/seed {key}")
        seen.add(key)
        version = (result["suite_version"], result["suite_hash"])
        first = versions.setdefault(result["suite"], (version, path, set(result["tasks"])))
        if first[0] != version:
            raise ResultsError(
                f"{path}: suite {result['suite']!r} version {version[0]} (hash {version[1]}) "
                f"differs from {first[1]}'s version {first[0][0]} (hash {first[0][1]}): "
                "results of different suite versions are never compared"
            )
        if set(result["tasks"]) != first[2]:  # a suite this package cannot check by name
            raise ResultsError(
                f"{path}: the tasks {sorted(result['tasks'])} differ from {first[1]}'s "
                f"{sorted(first[2])} for one suite version: results of different task sets "
                "are never compared"
            )
        results.append(result)
    return results


def seed_set(result: dict[str, Any]) -> str:
    """The episodes a result was played on: ``"test"`` (also for files without ``seeds``) or
    ``"calibration"``."""
    return result.get("seeds", "test")


__all__ = [
    "SCHEMA",
    "ResultsError",
    "load_results",
    "make_result",
    "seed_set",
    "validate",
    "write_result",
]
