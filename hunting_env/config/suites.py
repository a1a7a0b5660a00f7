"""The benchmark's suites resolved: a task's configuration, a suite's content and its hash."""

from __future__ import annotations

import dataclasses
import hashlib
import json
from typing import Any

from hunting_env.config.hunting_config import HuntingConfig
from hunting_env.config.sections import REWARD_WEIGHTS
from hunting_env.config.tasks import (
    SEED_SETS,
    SUITE_VERSIONS,
    SUITES,
    TASKS,
    WORST_CASE,
    Suite,
    Task,
)

ADDED_WITH_REWARD_V2 = ("reward_version", *REWARD_WEIGHTS[2])
"""Configuration fields that reward version 2 added, left out of a task's content in the suites
made before them (whose hashes thus hold); the calibrated suites (version 2 of the tiers on)
hold every field, so a task trained on its reward is that reward's."""


def get_task(name: str) -> Task:
    """The task named ``name``, or a ``ValueError`` that lists the tasks."""
    if not isinstance(name, str) or name not in TASKS:
        raise ValueError(f"unknown task {name!r}; allowed: {', '.join(TASKS)}")
    return TASKS[name]


def get_suite(name: str, version: int | None = None) -> Suite:
    """The suite ``name`` at ``version`` (the current one by default), or a ``ValueError`` that
    lists the suites or the suite's versions."""
    if not isinstance(name, str) or name not in SUITES:
        raise ValueError(f"unknown suite {name!r}; allowed: {', '.join(SUITES)}")
    if version is None:
        return SUITES[name]
    versions = SUITE_VERSIONS[name]
    if isinstance(version, bool) or version not in versions:
        allowed = ", ".join(map(str, versions))
        raise ValueError(f"suite {name!r} has no version {version!r}; allowed: {allowed}")
    return versions[version]


def get_suite_tasks(name: str, version: int | None = None) -> tuple[str, ...]:
    """The names of the tasks of the suite ``name`` at ``version`` (the current one by
    default), or a ``ValueError`` that lists the suites or the versions."""
    return get_suite(name, version).tasks


def suite_first_seed(suite: str, version: int | None, seeds: str) -> int | None:
    """The first seed of the ``seeds`` (:data:`SEED_SETS`) of a suite's version: ``None`` for
    its tasks' own test seeds, the suite's calibration seed for ``"calibration"``; a
    ``ValueError`` names a seed set that is not one of them or that the suite does not have."""
    if seeds not in SEED_SETS:
        raise ValueError(f"seeds {seeds!r}; allowed: {', '.join(SEED_SETS)}")
    spec = get_suite(suite, version)
    if seeds == "test":
        return None
    if spec.calibration_seed is None:
        raise ValueError(
            f"suite {suite!r} version {spec.version} has no calibration seeds; allowed: test "
            "(it is a track, or a tier of version 1, calibrated on its test seeds)"
        )
    return spec.calibration_seed


def task_config(name: str, **changes: Any) -> HuntingConfig:
    """The configuration of the task ``name``, with ``changes`` applied last."""
    get_task(name)
    return HuntingConfig.from_scenario(name, **changes)


def task_content(name: str, every_field: bool = False) -> dict[str, Any]:
    """What a task is, as JSON values: how it is played and every field of its configuration
    (defaults included, so that a changed default changes the content); without
    ``every_field``, the fields reward version 2 added are left out (the suites made before
    them)."""
    spec = get_task(name)
    config = dataclasses.asdict(task_config(name))
    for field in () if every_field else ADDED_WITH_REWARD_V2:
        del config[field]
    content = {
        "name": name,
        "scenario": spec.scenario,
        "changes": dict(spec.changes),
        "episodes": spec.episodes,
        "test_seed": spec.test_seed,
        "metrics": list(spec.metrics),
        "config": json.loads(json.dumps(config, sort_keys=True, default=list)),
    }
    if spec.prey:  # only where there is one: the other tasks' contents stay as they were
        content["prey"] = spec.prey
    return content


def suite_content(name: str, version: int | None = None) -> dict[str, Any]:
    """A suite's version and its tasks' contents, in order (the current version by default);
    a calibrated suite's also its calibration seed and the worst-case protocol."""
    suite = get_suite(name, version)
    calibrated = suite.calibration_seed is not None
    content = {
        "suite": name,
        "version": suite.version,
        "tasks": [task_content(task, every_field=calibrated) for task in suite.tasks],
    }
    if calibrated:
        content["calibration_seed"] = suite.calibration_seed
        content["worst_case"] = WORST_CASE.options()
    return content


def suite_hash(name: str, version: int | None = None) -> str:
    """The first 16 hexadecimal digits of the SHA-256 of the suite's content as canonical
    JSON: two results files with the same hash were played on the same tasks."""
    text = json.dumps(suite_content(name, version), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


__all__ = [
    "get_suite",
    "get_suite_tasks",
    "get_task",
    "suite_content",
    "suite_first_seed",
    "suite_hash",
    "task_config",
]
