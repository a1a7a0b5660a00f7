"""The reward: formation-error shaping, a precision bonus, a control cost and a capture bonus.

Per pursuer ``i``, after the transition (nothing is cached or changed here)::

    r_i = - w_err  * (min(|e_r| / r0, 10) + |e_beta| / pi)
          + w_prec * exp(-(e_r / tol_r)^2 / 2 - (e_beta / tol_beta)^2 / 2)
          - w_ctrl * |u_i|^2
          + capture_bonus * [the capture hold time is completed at this step]
          - w_coll * [the pursuer touched an obstacle, a wall or a pursuer in this step]

with ``u_i`` the clipped normalised action. The shaping term alone tends to settle a learner at
small offsets just outside a tight capture tolerance; the narrow Gaussian pays for precision
close to the slot (docs/eval/README.md). With ``reward_sharing='team'``
every pursuer receives the team mean. A prey that is an agent receives the negative of the
team mean (:func:`prey_reward`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hunting_env.model.compiled import field_positions, njit, pack
from hunting_env.model.sim import Measurement

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig

ERROR_CLIP = 10.0
"""The distance part of the shaping term is clipped at this many ``r0``: bounded rewards."""


def formation_error(meas: Measurement, cfg: HuntingConfig) -> np.ndarray:
    """``(B, n)``: ``min(|e_r| / r0, 10) + |e_beta| / pi``, the shaping term's error."""
    return np.minimum(np.abs(meas.err_r) / cfg.r0, ERROR_CLIP) + np.abs(meas.err_beta) / np.pi


def reward(
    meas: Measurement,
    actions: np.ndarray,
    newly_captured: np.ndarray,
    cfg: HuntingConfig,
    contacts: np.ndarray | None = None,
) -> np.ndarray:
    """Rewards ``(B, n)`` float64 for normalised actions ``(B, n, 2)``, ``(B,)`` flags of
    the episodes whose capture is completed at this step and ``(B, n)`` flags of the pursuers
    in contact during it (``sim.HuntingState.contacts``; ``None``: none)."""
    precision = np.exp(
        -0.5 * (meas.err_r / cfg.capture_tol_r) ** 2
        - 0.5 * (meas.err_beta / cfg.capture_tol_beta) ** 2
    )
    clipped = np.clip(actions, -1.0, 1.0)
    effort = (clipped * clipped).sum(axis=-1)
    rewards = (
        -cfg.reward_error_weight * formation_error(meas, cfg)
        + cfg.reward_precision_weight * precision
        - cfg.reward_control_weight * effort
        + cfg.capture_bonus * newly_captured[:, None]
    )
    if contacts is not None and cfg.has_world:
        rewards = rewards - cfg.reward_collision_weight * contacts
    if cfg.team_reward:
        rewards = np.broadcast_to(rewards.mean(axis=-1, keepdims=True), rewards.shape).copy()
    return rewards


def prey_reward(pursuer_rewards: np.ndarray) -> np.ndarray:
    """The reward ``(B,)`` of a prey that is an agent (``prey_mode="agent"``), from the
    pursuers' rewards ``(B, n)``: the negative of their team mean, capture bonus included, so
    that the prey and the team play a zero-sum game."""
    return -pursuer_rewards.mean(axis=-1)


# --- scalar form, for the compiled step (core/compiled_step.py) -----------------------------------

REWARD_PARAMS = (
    "r0",
    "capture_tol_r",
    "capture_tol_beta",
    "reward_error_weight",
    "reward_precision_weight",
    "reward_control_weight",
    "capture_bonus",
    "reward_collision_weight",
)
"""The ``HuntingConfig`` fields :func:`reward_one` reads, in the order :func:`reward_params`
packs them: a new term's weight is added here and in the two forms, nowhere else."""

W = field_positions("RewardParam", REWARD_PARAMS)
"""Where each of :data:`REWARD_PARAMS` sits in :func:`reward_params`."""


def reward_params(cfg: HuntingConfig) -> np.ndarray:
    """The configuration's :data:`REWARD_PARAMS`, packed for :func:`reward_one`."""
    return pack(cfg, REWARD_PARAMS)


@njit
def reward_one(err_r, err_beta, u0, u1, completed, touched, w):
    """:func:`reward` of one pursuer, before any team sharing, and its shaping error
    (:func:`formation_error`). ``u0``, ``u1`` are the clipped normalised action; ``completed``
    whether the capture hold time is completed at this step; ``touched`` whether the pursuer
    was in contact during it; ``w`` is :func:`reward_params`."""
    shaping = min(abs(err_r) / w[W.r0], ERROR_CLIP) + abs(err_beta) / math.pi
    precision = math.exp(
        -0.5 * (err_r / w[W.capture_tol_r]) ** 2 - 0.5 * (err_beta / w[W.capture_tol_beta]) ** 2
    )
    value = (
        -w[W.reward_error_weight] * shaping
        + w[W.reward_precision_weight] * precision
        - w[W.reward_control_weight] * (u0 * u0 + u1 * u1)
        + (w[W.capture_bonus] if completed else 0.0)
        - (w[W.reward_collision_weight] if touched else 0.0)
    )
    return value, shaping
