"""Drive a PettingZoo environment dict-to-dict with a batched policy."""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

Policy = Callable[[np.ndarray], np.ndarray]
"""Observations ``(..., d)`` to normalised actions ``(..., 2)``."""


class DictPolicy:
    """Wraps a batched policy: ``{agent: obs}`` in, ``{agent: action}`` out, one batched call."""

    def __init__(self, policy: Policy) -> None:
        self.policy = policy

    def __call__(self, observations: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        agents = list(observations)
        if not agents:
            return {}
        actions = self.policy(np.stack([observations[a] for a in agents]))
        return {agent: actions[i] for i, agent in enumerate(agents)}
