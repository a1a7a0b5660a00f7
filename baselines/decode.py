"""Physical quantities rebuilt from observations, for scripted policies.

Scripted policies see exactly what a learned policy sees: the normalised observation of
``hunting_env.observation``. They undo the normalisation with the configuration's scales
(``r0``, the speed scale, ``v_max``), which are constants of the task, not state.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hunting_env.config import HuntingConfig
from hunting_env.observation import (
    ERR_BETA_COS,
    ERR_BETA_SIN,
    ERR_R,
    HEADING_COS,
    HEADING_SIN,
    INV_TEAM_SIZE,
    OBS_DIM,
    OBS_DIM_V1,
    RANGE_RATE,
    SPEED,
    TANGENTIAL_RATE,
    TEAM_ERR_BETA,
    TEAM_ERR_R,
)


class Decoded(NamedTuple):
    """Per-pursuer quantities in SI units, each ``(...)``."""

    r: np.ndarray
    err_r: np.ndarray
    err_beta: np.ndarray
    r_dot: np.ndarray
    tangential: np.ndarray
    speed: np.ndarray
    alpha: np.ndarray
    team_sum_r: np.ndarray
    """``sum_j (r_j - r0)``."""
    team_sum_beta: np.ndarray
    """``sum_j wrap(beta_j - phi_j)``."""
    team_size: np.ndarray
    """``n``, from ``1 / n`` in the observation."""


def check_observations(obs: np.ndarray) -> np.ndarray:
    """``obs`` as float64 ``(..., d)`` with ``d`` the size of observation version 0 or 1;
    raises ``ValueError`` for other shapes or NaN. Version 1 starts with version 0's fields,
    which are all a scripted law reads."""
    obs = np.asarray(obs, dtype=np.float64)
    if obs.shape[-1:] not in ((OBS_DIM,), (OBS_DIM_V1,)):
        raise ValueError(
            f"observations have shape {obs.shape}; allowed: (..., {OBS_DIM}) or (..., {OBS_DIM_V1})"
        )
    if not np.isfinite(obs).all():
        raise ValueError("observations contain NaN or inf; allowed: finite numbers")
    return obs


def decode(obs: np.ndarray, cfg: HuntingConfig) -> Decoded:
    """Rebuild SI quantities from observations ``(..., OBS_DIM)``."""
    obs = check_observations(obs)
    scale = cfg.speed_scale
    err_r = cfg.r0 * obs[..., ERR_R]
    team_size = np.rint(1.0 / np.maximum(obs[..., INV_TEAM_SIZE], 1e-6))
    return Decoded(
        r=cfg.r0 + err_r,
        err_r=err_r,
        err_beta=np.arctan2(obs[..., ERR_BETA_SIN], obs[..., ERR_BETA_COS]),
        r_dot=scale * obs[..., RANGE_RATE],
        tangential=scale * obs[..., TANGENTIAL_RATE],
        speed=max(abs(cfg.v_min), cfg.v_max) * obs[..., SPEED],
        alpha=np.arctan2(obs[..., HEADING_SIN], obs[..., HEADING_COS]),
        team_sum_r=team_size * cfg.r0 * obs[..., TEAM_ERR_R],
        team_sum_beta=team_size * np.pi * obs[..., TEAM_ERR_BETA],
        team_size=team_size,
    )
