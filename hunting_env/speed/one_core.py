"""Pinning a benchmark to one CPU, so that its figures compare with the anchors' (one core)."""

from __future__ import annotations

import os


def pin_to_one_core() -> str:
    try:
        core = sorted(os.sched_getaffinity(0))[0]
        os.sched_setaffinity(0, {core})
        return f"pinned to CPU {core}"
    except (AttributeError, OSError):
        return "not pinned (no sched_setaffinity)"


def unpin(cpus: set[int] | None) -> None:
    """Give the process back the CPUs ``cpus`` it had before ``pin_to_one_core``."""
    if cpus is not None:
        os.sched_setaffinity(0, cpus)
