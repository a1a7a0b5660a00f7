"""What one step of the batched core returns (``BatchStep``), and the keys of its infos."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

INFO_KEYS = (
    "distance_error",
    "bearing_error",
    "formation_error",
    "captured",
    "is_success",
    "time",
    "collisions",
)
"""Keys of the per-step information, the same at reset and at every step. ``collisions`` is
1 where the pursuer touched an obstacle, a wall or another pursuer during the step, else 0."""
PURSUER_INFO_KEYS = ("distance_error", "bearing_error", "collisions")
"""The keys of :data:`INFO_KEYS` that hold one value per pursuer."""
EPISODE_INFO_KEYS = ("formation_error", "captured", "is_success", "time")
"""The keys of :data:`INFO_KEYS` that hold one value per episode (the others, one per pursuer)."""


class BatchStep(NamedTuple):
    """What one batched step returns; every array has the batch axis first."""

    obs: np.ndarray
    """``(B, n, obs_dim(cfg))`` float32; for auto-reset slots, the new episode's first
    observation."""
    rewards: np.ndarray
    """``(B, n)`` float64."""
    terminated: np.ndarray
    """``(B,)`` bool: the prey was captured (never, with ``terminate_on_capture=False``)."""
    truncated: np.ndarray
    """``(B,)`` bool: ``max_cycles`` steps passed (without capture, where capture ends it)."""
    infos: dict[str, np.ndarray]
    """:data:`INFO_KEYS` to ``(B, n)`` or ``(B,)`` arrays (of the new episode where auto-reset)."""
    final_obs: np.ndarray | None
    """With auto-reset, ``(B, n, obs_dim(cfg))`` last observations of the episodes that ended."""
    final_infos: dict[str, np.ndarray] | None
    """With auto-reset, the infos of the episodes that ended, at their last step."""
    prey_obs: np.ndarray | None = None
    """With ``prey_mode="agent"``, ``(B, prey_obs_dim(n))`` float32 prey observations
    (``prey_observation.py``), of the new episode where auto-reset; else ``None``."""
    prey_rewards: np.ndarray | None = None
    """With ``prey_mode="agent"``, ``(B,)`` float64: ``reward.prey_reward``; else ``None``."""
    final_prey_obs: np.ndarray | None = None
    """With ``prey_mode="agent"`` and auto-reset, the prey's last observations."""


__all__ = ["EPISODE_INFO_KEYS", "INFO_KEYS", "BatchStep"]
