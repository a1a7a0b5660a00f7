"""Physical quantities rebuilt from observations, for scripted policies.

Scripted policies see exactly what a learned policy sees: the normalised observation of
``hunting_env.observe.observation``. They undo the normalisation with the configuration's scales
(``r0``, the speed scale, ``v_max``), which are constants of the task, not state.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hunting_env.config import HuntingConfig
from hunting_env.observe.observation import (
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
    obs_dim,
    obs_fields,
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


def check_observations(
    obs: np.ndarray, cfg: HuntingConfig | None = None, sizes: set[int] | None = None
) -> np.ndarray:
    """``obs`` as float64 ``(..., d)`` with ``d`` the size of observation version 0 or 1 (or
    of ``cfg``'s observation, with its world fields, or one of ``sizes``); raises
    ``ValueError`` for other shapes or NaN. Every layout starts with version 0's fields, which
    are all the cooperative law reads."""
    obs = np.asarray(obs, dtype=np.float64)
    allowed = {OBS_DIM, OBS_DIM_V1} | ({obs_dim(cfg)} if cfg is not None else set())
    allowed |= sizes or set()
    if obs.ndim == 0 or obs.shape[-1] not in allowed:
        sizes = " or ".join(f"(..., {size})" for size in sorted(allowed))
        raise ValueError(f"observations have shape {obs.shape}; allowed: {sizes}")
    if not np.isfinite(obs).all():
        raise ValueError("observations contain NaN or inf; allowed: finite numbers")
    return obs


def action_limits(obs: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """Each pursuer's ``(a_max, omega_max)``, ``(..., 2)``: the team's, or in a mixed team the
    pursuer's own, rebuilt from its ``A_MAX`` and ``OMEGA_MAX`` fields (their share of the
    team's largest)."""
    if not cfg.is_mixed_team:
        return np.broadcast_to(np.array([cfg.a_max, cfg.omega_max]), np.shape(obs)[:-1] + (2,))
    names = obs_fields(cfg)
    share = np.stack([obs[..., names.index("A_MAX")], obs[..., names.index("OMEGA_MAX")]], -1)
    return share * cfg.pursuer_limits[:, :2].max(axis=0)


def decode(obs: np.ndarray, cfg: HuntingConfig) -> Decoded:
    """Rebuild SI quantities from observations ``(..., OBS_DIM)``."""
    obs = check_observations(obs, cfg)
    scale = cfg.speed_scale
    err_r = cfg.r0 * obs[..., ERR_R]
    team_size = np.rint(1.0 / np.maximum(obs[..., INV_TEAM_SIZE], 1e-6))
    return Decoded(
        r=cfg.r0 + err_r,
        err_r=err_r,
        err_beta=np.arctan2(obs[..., ERR_BETA_SIN], obs[..., ERR_BETA_COS]),
        r_dot=scale * obs[..., RANGE_RATE],
        tangential=scale * obs[..., TANGENTIAL_RATE],
        speed=cfg.pursuer_speed_scale * obs[..., SPEED],
        alpha=np.arctan2(obs[..., HEADING_SIN], obs[..., HEADING_COS]),
        team_sum_r=team_size * cfg.r0 * obs[..., TEAM_ERR_R],
        team_sum_beta=team_size * np.pi * obs[..., TEAM_ERR_BETA],
        team_size=team_size,
    )


def prey_speed(d: Decoded) -> np.ndarray:
    """The prey's speed, rebuilt from the rates: its velocity along and across the line of
    sight is ``v_p (cos, sin)(theta_p - beta_i) = (r' + v cos alpha, r beta' + v sin alpha)``
    (eq. 3 solved for the prey)."""
    return np.hypot(d.r_dot + d.speed * np.cos(d.alpha), d.tangential + d.speed * np.sin(d.alpha))
