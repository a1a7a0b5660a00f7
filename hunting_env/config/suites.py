"""The benchmark's suites resolved: a task's configuration, a suite's content and its hash."""

from __future__ import annotations

import dataclasses
import hashlib
import json
from typing import Any

from hunting_env.config.hunting_config import HuntingConfig
from hunting_env.config.sections import REWARD_WEIGHTS
from hunting_env.config.tasks import SUITES, TASKS, Task

ADDED_WITH_REWARD_V2 = ("reward_version", *REWARD_WEIGHTS[2])
"""Configuration fields that reward version 2 added, left out of a task's content: the
benchmark scores capture, not return, and without them the hashes of the suites made before
them hold (a task that trains on its reward names it in its ``changes``)."""


def get_task(name: str) -> Task:
    """The task named ``name``, or a ``ValueError`` that lists the tasks."""
    if not isinstance(name, str) or name not in TASKS:
        raise ValueError(f"unknown task {name!r}; allowed: {', '.join(TASKS)}")
    return TASKS[name]


def get_suite_tasks(name: str) -> tuple[str, ...]:
    """The names of the tasks of the suite ``name``, or a ``ValueError`` that lists the suites."""
    if name not in SUITES:
        raise ValueError(f"unknown suite {name!r}; allowed: {', '.join(SUITES)}")
    return SUITES[name].tasks


def task_config(name: str, **changes: Any) -> HuntingConfig:
    """The configuration of the task ``name``, with ``changes`` applied last."""
    get_task(name)
    return HuntingConfig.from_scenario(name, **changes)


def task_content(name: str) -> dict[str, Any]:
    """What a task is, as JSON values: how it is played and every field of its configuration
    (defaults included, so that a changed default changes the content)."""
    spec = get_task(name)
    config = dataclasses.asdict(task_config(name))
    for field in ADDED_WITH_REWARD_V2:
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


def suite_content(name: str) -> dict[str, Any]:
    """A suite's version and its tasks' contents, in order."""
    get_suite_tasks(name)
    suite = SUITES[name]
    return {
        "suite": name,
        "version": suite.version,
        "tasks": [task_content(task) for task in suite.tasks],
    }


def suite_hash(name: str) -> str:
    """The first 16 hexadecimal digits of the SHA-256 of the suite's content as canonical
    JSON: two results files with the same hash were played on the same tasks."""
    text = json.dumps(suite_content(name), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


__all__ = ["get_suite_tasks", "get_task", "suite_content", "suite_hash", "task_config"]
