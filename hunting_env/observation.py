"""The per-pursuer observation: its named layout, its bounds and its computation.

Each pursuer sees, egocentrically and normalised, everything the cooperative law (eq. 23)
needs: its own formation error, the relative rates, its speed and heading relative to the line
of sight, and the team's summed error (as a mean, with ``1/n`` so the sum can be rebuilt).
Read fields by name, ``obs[..., ERR_R]``, never by number.

====  ==================  ==================================================  =============
idx   name                meaning                                             range
====  ==================  ==================================================  =============
0     ``ERR_R``           ``(r_i - r0) / r0``, distance clipped               [-1, c - 1]
1     ``ERR_BETA``        ``wrap(beta_i - phi_i) / pi``                       [-1, 1]
2     ``ERR_BETA_SIN``    ``sin(beta_i - phi_i)``                             [-1, 1]
3     ``ERR_BETA_COS``    ``cos(beta_i - phi_i)``                             [-1, 1]
4     ``RANGE_RATE``      ``r_i' / s``                                        [-1, 1]
5     ``TANGENTIAL_RATE`` ``r_i beta_i' / s``                                 [-1, 1]
6     ``SPEED``           ``v_i / max(|v_min|, v_max)``                       [-1, 1]
7     ``HEADING_SIN``     ``sin(theta_i - beta_i)``                           [-1, 1]
8     ``HEADING_COS``     ``cos(theta_i - beta_i)``                           [-1, 1]
9     ``TEAM_ERR_R``      ``mean_j (r_j - r0) / r0``, distances clipped       [-1, c - 1]
10    ``TEAM_ERR_BETA``   ``mean_j wrap(beta_j - phi_j) / pi``                [-1, 1]
11    ``INV_TEAM_SIZE``   ``1 / n``                                           [0, 1]
====  ==================  ==================================================  =============

``c`` is ``obs_distance_clip`` and ``s = max(|v_min|, v_max) + v_p`` bounds every relative
speed, so the rates are exact, not clipped.
"""

from __future__ import annotations

import numpy as np

from hunting_env.config import HuntingConfig
from hunting_env.sim import Measurement

OBS_FIELDS = (
    "ERR_R",
    "ERR_BETA",
    "ERR_BETA_SIN",
    "ERR_BETA_COS",
    "RANGE_RATE",
    "TANGENTIAL_RATE",
    "SPEED",
    "HEADING_SIN",
    "HEADING_COS",
    "TEAM_ERR_R",
    "TEAM_ERR_BETA",
    "INV_TEAM_SIZE",
)
"""Field names in observation order."""
(
    ERR_R,
    ERR_BETA,
    ERR_BETA_SIN,
    ERR_BETA_COS,
    RANGE_RATE,
    TANGENTIAL_RATE,
    SPEED,
    HEADING_SIN,
    HEADING_COS,
    TEAM_ERR_R,
    TEAM_ERR_BETA,
    INV_TEAM_SIZE,
) = range(len(OBS_FIELDS))
OBS_DIM = len(OBS_FIELDS)


def observation_bounds(cfg: HuntingConfig) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds ``(OBS_DIM,)`` float32 of one pursuer's observation."""
    low = -np.ones(OBS_DIM, dtype=np.float32)
    high = np.ones(OBS_DIM, dtype=np.float32)
    high[ERR_R] = high[TEAM_ERR_R] = cfg.obs_distance_clip - 1.0
    low[INV_TEAM_SIZE] = 0.0
    return low, high


def observe(
    meas: Measurement,
    speeds: np.ndarray,
    cfg: HuntingConfig,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """Observations ``(B, n, OBS_DIM)`` float32 from a measurement and pursuer speeds ``(B, n)``.

    ``bounds`` are :func:`observation_bounds` of ``cfg``, passed by callers that keep them.
    """
    rel = meas.rel
    n = cfg.n_pursuers
    obs = np.empty(meas.err_r.shape + (OBS_DIM,), dtype=np.float32)
    err_r = np.minimum(rel.r, cfg.obs_distance_clip * cfg.r0) / cfg.r0 - 1.0
    err_beta = meas.err_beta / np.pi
    obs[..., ERR_R] = err_r
    obs[..., ERR_BETA] = err_beta
    obs[..., ERR_BETA_SIN] = np.sin(meas.err_beta)
    obs[..., ERR_BETA_COS] = np.cos(meas.err_beta)
    scale = 1.0 / cfg.speed_scale
    obs[..., RANGE_RATE] = rel.r_dot * scale
    obs[..., TANGENTIAL_RATE] = rel.tangential * scale
    obs[..., SPEED] = speeds / max(abs(cfg.v_min), cfg.v_max)
    obs[..., HEADING_SIN] = np.sin(rel.alpha)
    obs[..., HEADING_COS] = np.cos(rel.alpha)
    obs[..., TEAM_ERR_R] = err_r.mean(axis=-1, keepdims=True)
    obs[..., TEAM_ERR_BETA] = err_beta.mean(axis=-1, keepdims=True)
    obs[..., INV_TEAM_SIZE] = 1.0 / n
    # Rounding to float32 can step a value a hair past its bound: keep the space's promise.
    low, high = observation_bounds(cfg) if bounds is None else bounds
    return np.clip(obs, low, high, out=obs)
