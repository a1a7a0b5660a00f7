"""The team summary of the prey's observation version 1 (``prey_obs_version=1``): what the
whole team looks like from the prey, in fields whose number does not depend on the team size,
so that one prey policy plays every ``n`` (docs/environments/prey.md).

==================  ===============================================================  ==========
name                meaning                                                          range
==================  ===============================================================  ==========
``TEAM_THREAT``     ``r0 |s| / (1 + r0 |s|)``, ``s = sum_i (p - p_i) / |p - p_i|^2``  [0, 1]
                    over every pursuer: eq. 26's escape direction, weighted by
                    closeness
``TEAM_THREAT_SIN`` ``sin(angle(s) - theta_p)`` (``0`` when ``s = 0``)              [-1, 1]
``TEAM_THREAT_COS`` ``cos(angle(s) - theta_p)`` (``1`` when ``s = 0``)               [-1, 1]
``LARGEST_GAP``     the widest angle between neighbouring pursuers seen from the     [0, 1]
                    prey, over ``2 pi``
``GAP_SIN``         ``sin`` of that gap's bisector relative to ``theta_p``           [-1, 1]
``GAP_COS``         ``cos`` of the same                                              [-1, 1]
``MEAN_DISTANCE``   the mean of ``r_i / (r_i + r0)``                                 [0, 1]
==================  ===============================================================  ==========
"""

from __future__ import annotations

import numpy as np

from hunting_env.model.dynamics import THETA, X, Y
from hunting_env.model.relative import R_EPS

TEAM_FIELDS = (
    "TEAM_THREAT",
    "TEAM_THREAT_SIN",
    "TEAM_THREAT_COS",
    "LARGEST_GAP",
    "GAP_SIN",
    "GAP_COS",
    "MEAN_DISTANCE",
)
"""The team summary's fields, in order."""
TEAM_THREAT, TEAM_THREAT_SIN, TEAM_THREAT_COS, LARGEST_GAP, GAP_SIN, GAP_COS, MEAN_DISTANCE = range(
    len(TEAM_FIELDS)
)
TEAM_LOW = np.array([0.0, -1.0, -1.0, 0.0, -1.0, -1.0, 0.0], dtype=np.float32)
"""The fields' lower bounds (every upper bound is 1)."""


def team_summary(bodies: np.ndarray, r: np.ndarray, r0: float) -> np.ndarray:
    """The summary ``(B, len(TEAM_FIELDS))`` float64 of ``bodies (B, n + 1, 4)``, the
    pursuers then the prey, whose distances to the prey are ``r (B, n)``."""
    n = bodies.shape[1] - 1
    prey = bodies[:, n]
    theta_p = prey[:, THETA]
    dx = prey[:, None, X] - bodies[:, :n, X]
    dy = prey[:, None, Y] - bodies[:, :n, Y]
    weight = 1.0 / np.maximum(dx * dx + dy * dy, R_EPS * R_EPS)  # as prey.threat_direction
    sx, sy = (dx * weight).sum(axis=-1), (dy * weight).sum(axis=-1)
    size = r0 * np.hypot(sx, sy)
    threat = np.arctan2(sy, sx) - theta_p
    out = np.empty((len(r), len(TEAM_FIELDS)))
    out[:, TEAM_THREAT] = size / (1.0 + size)
    out[:, TEAM_THREAT_SIN] = np.where(size > 0.0, np.sin(threat), 0.0)
    out[:, TEAM_THREAT_COS] = np.where(size > 0.0, np.cos(threat), 1.0)
    bearings = np.sort(np.arctan2(-dy, -dx), axis=-1)  # from the prey to each pursuer
    gaps = np.diff(bearings, axis=-1, append=bearings[:, :1] + 2.0 * np.pi)
    widest = np.argmax(gaps, axis=-1)
    gap = np.take_along_axis(gaps, widest[:, None], axis=-1)[:, 0]
    bisector = np.take_along_axis(bearings, widest[:, None], axis=-1)[:, 0] + 0.5 * gap
    out[:, LARGEST_GAP] = gap / (2.0 * np.pi)
    out[:, GAP_SIN] = np.sin(bisector - theta_p)
    out[:, GAP_COS] = np.cos(bisector - theta_p)
    out[:, MEAN_DISTANCE] = (r / (r + r0)).mean(axis=-1)
    return out


def team_threat_vector(summary: np.ndarray, r0: float) -> np.ndarray:
    """``s`` in the prey's frame ``(B, 2)``, rebuilt from the summary's fields ``(B, 7)``
    (``|s| = f / ((1 - f) r0)``)."""
    f = summary[..., TEAM_THREAT]
    size = f / (np.maximum(1.0 - f, 1e-12) * r0)
    return np.stack(
        [size * summary[..., TEAM_THREAT_COS], size * summary[..., TEAM_THREAT_SIN]], -1
    )


__all__ = ["TEAM_FIELDS", "TEAM_LOW", "team_summary", "team_threat_vector"]
