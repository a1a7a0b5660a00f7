"""Policies with memory: how a rollout tells a policy that episodes of its batch have started.

A policy is a batched callable, ``obs (B, ...) -> actions (B, ...)``, whose leading axis is
the episode. A policy with memory (a recurrent network, ``training.policy.LearnedPolicy`` of a
``recurrent_ppo`` run) also has ``episodes_started(starts)``: ``starts (B,)`` bool marks the
episodes whose next observation is their first, and the policy forgets what it remembered of
them. Every rollout of the package calls :func:`start_episodes` at reset and after each
auto-reset; policies without memory have nothing to forget, and it does nothing for them.
"""

from __future__ import annotations

import numpy as np


def start_episodes(policy, starts) -> None:
    """Tell ``policy`` which episodes of its batch start now (``starts``: ``(B,)`` bool, or
    ``True`` for all); a policy without ``episodes_started`` is left as it is."""
    started = getattr(policy, "episodes_started", None)
    if started is not None:
        started(np.asarray(starts, dtype=bool))


def has_memory(policy) -> bool:
    """Whether ``policy`` remembers across steps (it has ``episodes_started``)."""
    return callable(getattr(policy, "episodes_started", None))
