"""The observation beyond version 0's fields: the fields version 1 adds
(``hunting_env.observe.observation``, ``OBS_FIELDS_V1``), then the world's.

Version 1's fields have a numpy form (:func:`version_1_fields`) and a compiled one
(:func:`version_1_fields_one`, one loop over episodes and pursuers) that the numba backend of
``BatchedHunting`` calls: made per configuration at every step, the numpy form's dozen array
operations on a few episodes cost more than the compiled step itself.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hunting_env.model.compiled import AVAILABLE, field_positions, njit, pack
from hunting_env.model.sim import Measurement
from hunting_env.observe.observation import (
    ALONG_VELOCITY,
    CROSS_VELOCITY,
    FINE_ERR_BETA,
    FINE_ERR_R,
    OBS_DIM,
    OBS_DIM_V1,
    PREY_HEADING_COS,
    PREY_HEADING_SIN,
    PREY_TURN_RATE,
)
from hunting_env.observe.world_observation import has_world_fields, team_limits

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig

V1_PARAMS = ("prey_omega_max", "capture_tol_r", "capture_tol_beta", "pursuer_speed_scale")
"""The ``HuntingConfig`` fields and properties version 1's fields read, packed by name for
:func:`version_1_fields_one`."""
W = field_positions("Version1Param", V1_PARAMS)


def version_1_params(cfg: HuntingConfig) -> np.ndarray:
    """``cfg``'s :data:`V1_PARAMS`, packed for :func:`version_1_fields_one`."""
    return pack(cfg, V1_PARAMS)


def extend(
    obs: np.ndarray,
    meas: Measurement,
    speeds: np.ndarray,
    prey_heading: np.ndarray,
    prey_turn_rate: np.ndarray,
    cfg: HuntingConfig,
    world: np.ndarray | None = None,
    compiled_params: np.ndarray | None = None,
) -> np.ndarray:
    """The observation of ``cfg`` from the version-0 one ``obs (B, n, OBS_DIM)``: the fields
    its version adds, then the world's.

    Args:
        obs: the version-0 fields, as ``observation.observe`` (or the compiled step)
            computes them.
        meas: the measurement they were computed from.
        speeds: pursuer speeds ``(B, n)``.
        prey_heading: the prey's heading ``theta_p`` ``(B,)``.
        prey_turn_rate: the prey's turn rate ``omega_p`` over the last step ``(B,)``.
        cfg: the configuration.
        world: the sensed world fields ``(B, n, world_observation.sensed_fields(cfg))``
            (``world_observation.observe_world``), where ``cfg`` has any.
        compiled_params: :func:`version_1_params` of ``cfg``, packed once by the caller:
            make version 1's fields with :func:`version_1_fields_one` (numba).

    Returns:
        ``obs`` itself for version 0 without world fields; else a new float32 array.
    """
    if cfg.obs_version == 1:
        if compiled_params is not None and AVAILABLE:
            out = np.empty(obs.shape[:-1] + (OBS_DIM_V1,), dtype=np.float32)
            rel = meas.rel
            version_1_fields_one(
                out, obs, rel.beta, rel.alpha, meas.err_r, meas.err_beta, speeds,
                prey_heading, prey_turn_rate, compiled_params,
            )  # fmt: skip
            obs = out
        else:
            obs = version_1_fields(obs, meas, speeds, prey_heading, prey_turn_rate, cfg)
    if not has_world_fields(cfg):
        return obs
    parts = [obs] if world is None else [obs, world]
    if cfg.is_mixed_team:
        parts.append(np.broadcast_to(team_limits(cfg), obs.shape[:-1] + (3,)))
    return np.concatenate(parts, axis=-1)


def version_1_fields(obs, meas, speeds, prey_heading, prey_turn_rate, cfg) -> np.ndarray:
    """Version 0's fields ``obs (B, n, OBS_DIM)`` followed by those version 1 adds."""
    rel = meas.rel
    out = np.empty(obs.shape[:-1] + (OBS_DIM_V1,), dtype=np.float32)
    out[..., :OBS_DIM] = obs
    turn = prey_turn_rate / cfg.prey_omega_max if cfg.prey_omega_max > 0 else 0.0 * prey_turn_rate
    out[..., PREY_TURN_RATE] = np.clip(turn, -1.0, 1.0)[:, None]
    prey_alpha = prey_heading[:, None] - rel.beta
    out[..., PREY_HEADING_SIN] = np.sin(prey_alpha)
    out[..., PREY_HEADING_COS] = np.cos(prey_alpha)
    out[..., FINE_ERR_R] = np.tanh(meas.err_r / (2.0 * cfg.capture_tol_r))
    out[..., FINE_ERR_BETA] = np.tanh(meas.err_beta / (2.0 * cfg.capture_tol_beta))
    speed = speeds / cfg.pursuer_speed_scale
    out[..., CROSS_VELOCITY] = speed * np.sin(rel.alpha)
    out[..., ALONG_VELOCITY] = speed * np.cos(rel.alpha)
    # The new fields lie in [-1, 1]; rounding to float32 can step one a hair past.
    tail = out[..., OBS_DIM:]
    np.clip(tail, -1.0, 1.0, out=tail)
    return out


@njit
def version_1_fields_one(out, obs, beta, alpha, err_r, err_beta, speeds, heading, turn_rate, w):
    """:func:`version_1_fields` into ``out (B, n, OBS_DIM_V1)`` float32, from ``obs (B, n,
    OBS_DIM)``, the lines of sight ``beta`` and the headings relative to them ``alpha (B, n)``,
    the errors ``err_r``, ``err_beta (B, n)``, the speeds ``(B, n)``, the prey's heading and
    turn rate ``(B,)``; ``w`` is ``V1_PARAMS`` packed."""
    omega_max, scale = w[W.prey_omega_max], w[W.pursuer_speed_scale]
    tol_r, tol_beta = w[W.capture_tol_r], w[W.capture_tol_beta]
    for b in range(out.shape[0]):
        turn = turn_rate[b] / omega_max if omega_max > 0 else 0.0 * turn_rate[b]
        for i in range(out.shape[1]):
            for f in range(OBS_DIM):
                out[b, i, f] = obs[b, i, f]
            out[b, i, PREY_TURN_RATE] = min(max(turn, -1.0), 1.0)
            prey_alpha = heading[b] - beta[b, i]
            out[b, i, PREY_HEADING_SIN] = math.sin(prey_alpha)
            out[b, i, PREY_HEADING_COS] = math.cos(prey_alpha)
            out[b, i, FINE_ERR_R] = math.tanh(err_r[b, i] / (2.0 * tol_r))
            out[b, i, FINE_ERR_BETA] = math.tanh(err_beta[b, i] / (2.0 * tol_beta))
            speed = speeds[b, i] / scale
            out[b, i, CROSS_VELOCITY] = speed * math.sin(alpha[b, i])
            out[b, i, ALONG_VELOCITY] = speed * math.cos(alpha[b, i])
            for f in range(OBS_DIM, OBS_DIM_V1):
                out[b, i, f] = min(max(out[b, i, f], np.float32(-1.0)), np.float32(1.0))


__all__ = ["V1_PARAMS", "extend", "version_1_fields", "version_1_fields_one", "version_1_params"]
