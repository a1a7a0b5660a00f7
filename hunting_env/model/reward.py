"""The pursuers' reward, in two versions (``reward_version``; docs/environments/hunting.md).

Per pursuer ``i``, after the transition (nothing is cached or changed here), with the formation
error ``E_i = min(|e_r| / r0, 10) + |e_beta| / pi``, the distance from the slot in units of
``r0``, ``D_i = min(|p_i - p_slot_i| / r0, 10) = min(sqrt(e_r^2 + 4 r_i r0 sin^2(e_beta / 2)) /
r0, 10)``, and the in-slot Gaussian ``g_i = exp(-(e_r / tol_r)^2 / 2 - (e_beta / tol_beta)^2 /
2)``.

Version 2 (``Hunting-v2``, the default)::

    r_i = shaping_weight * (D_i(before the step) - D_i(after it))
          - slot_weight  * (1 - g_i)
          - w_ctrl * |u_i|^2
          + capture_reward * [the capture hold time is completed at this step]
          - contact_weight * [the pursuer touched an obstacle, a wall or a pursuer]

The first term is the per-step decrease of a potential, ``Phi = -shaping_weight * D_i`` (Ng, Harada
& Russell 1999; VMAS's convention, ``prev_shaping - shaping``): over an episode it sums to the
decrease of the error from the start, whatever the path, so it rewards getting closer without paying
for any way of staying away. It is undiscounted (``gamma = 1``); under a learner's discount ``gamma
< 1`` it equals the discounted potential difference ``gamma * Phi(s') - Phi(s)`` plus ``(1 - gamma)
* Phi(s')``, a cost of the remaining error that only pulls harder toward the slots. Every other term
but the capture is a cost, zero in the slot: so the return of capturing exceeds that of any way of
not capturing, and capturing sooner exceeds capturing later, at every discount
(``tests/model/test_capture_is_optimal.py``). The slot's distance, unlike ``E_i``, changes in a step
by at most ``(v_i + v_p) dt / r0`` (two points at bounded speeds), so the shaping is bounded by
``shaping_weight`` times that (1.5 at the defaults' top speeds, under 1 with random actions) without
the jumps of the bearing error near the prey; the costs are bounded by their weights. An episode
returns ``O(10-100)``.

Version 1 (``Hunting-v0`` and ``-v1``, the reward of releases up to 0.3)::

    r_i = - w_err  * E_i
          + w_prec * g_i
          - w_ctrl * |u_i|^2
          + capture_bonus * [the capture hold time is completed at this step]
          - w_coll * [the pursuer touched an obstacle, a wall or a pursuer in this step]

Its episodes return about -4,500, and its precision bonus pays more for hovering beside the
slots for the rest of an episode than the capture that ends it (docs/environments/hunting.md,
"Rewards").

``u_i`` is the clipped normalised action. With ``reward_sharing='team'`` every pursuer
receives the team mean. A prey that is an agent receives the negative of the team mean
(:func:`prey_reward`).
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
    """``(B, n)``: ``E_i = min(|e_r| / r0, 10) + |e_beta| / pi``, the shaping term's error."""
    return np.minimum(np.abs(meas.err_r) / cfg.r0, ERROR_CLIP) + np.abs(meas.err_beta) / np.pi


def slot_distance(meas: Measurement, cfg: HuntingConfig) -> np.ndarray:
    """``(B, n)``: ``D_i``, each pursuer's distance from its slot in units of ``r0`` (clipped at
    10), from its formation errors: the slot and the pursuer lie ``r0`` and ``r_i = r0 + e_r``
    from the prey, ``e_beta`` apart in bearing."""
    r = cfg.r0 + meas.err_r
    squared = meas.err_r**2 + 4.0 * r * cfg.r0 * np.sin(0.5 * meas.err_beta) ** 2
    return np.minimum(np.sqrt(np.maximum(squared, 0.0)) / cfg.r0, ERROR_CLIP)


def reward(
    meas: Measurement,
    actions: np.ndarray,
    newly_captured: np.ndarray,
    cfg: HuntingConfig,
    contacts: np.ndarray | None = None,
    previous_error: np.ndarray | None = None,
) -> np.ndarray:
    """Rewards ``(B, n)`` float64 for normalised actions ``(B, n, 2)``, ``(B,)`` flags of
    the episodes whose capture is completed at this step, ``(B, n)`` flags of the pursuers
    in contact during it (``sim.HuntingState.contacts``; ``None``: none) and, for version 2,
    each pursuer's :func:`slot_distance` before the step, ``(B, n)``."""
    in_slot = np.exp(
        -0.5 * (meas.err_r / cfg.capture_tol_r) ** 2
        - 0.5 * (meas.err_beta / cfg.capture_tol_beta) ** 2
    )
    clipped = np.clip(actions, -1.0, 1.0)
    effort = (clipped * clipped).sum(axis=-1)
    touched = contacts is not None and cfg.has_world
    if cfg.reward_version == 1:
        rewards = (
            -cfg.reward_error_weight * formation_error(meas, cfg)
            + cfg.reward_precision_weight * in_slot
            - cfg.reward_control_weight * effort
            + cfg.capture_bonus * newly_captured[:, None]
        )
        if touched:
            rewards = rewards - cfg.reward_collision_weight * contacts
    else:
        if previous_error is None:
            raise ValueError("reward version 2 needs each pursuer's slot distance before the step")
        rewards = (
            cfg.shaping_weight * (previous_error - slot_distance(meas, cfg))
            - cfg.slot_weight * (1.0 - in_slot)
            - cfg.reward_control_weight * effort
            + cfg.capture_reward * newly_captured[:, None]
        )
        if touched:
            rewards = rewards - cfg.contact_weight * contacts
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
    "reward_version",
    "shaping_weight",
    "slot_weight",
    "capture_reward",
    "contact_weight",
)
"""The ``HuntingConfig`` fields :func:`reward_one` reads, in the order :func:`reward_params`
packs them: a new term's weight is added here and in the two forms, nowhere else."""

W = field_positions("RewardParam", REWARD_PARAMS)
"""Where each of :data:`REWARD_PARAMS` sits in :func:`reward_params`."""


def reward_params(cfg: HuntingConfig) -> np.ndarray:
    """The configuration's :data:`REWARD_PARAMS`, packed for :func:`reward_one`."""
    return pack(cfg, REWARD_PARAMS)


@njit
def formation_error_one(err_r, err_beta, r0):
    """:func:`formation_error` of one pursuer."""
    return min(abs(err_r) / r0, ERROR_CLIP) + abs(err_beta) / math.pi


@njit
def slot_distance_one(err_r, err_beta, r0):
    """:func:`slot_distance` of one pursuer."""
    squared = err_r * err_r + 4.0 * (r0 + err_r) * r0 * math.sin(0.5 * err_beta) ** 2
    return min(math.sqrt(max(squared, 0.0)) / r0, ERROR_CLIP)


@njit
def reward_one(err_r, err_beta, u0, u1, completed, touched, w, previous_error):
    """:func:`reward` of one pursuer, before any team sharing, and its formation error
    (:func:`formation_error`). ``u0``, ``u1`` are the clipped normalised action; ``completed``
    whether the capture hold time is completed at this step; ``touched`` whether the pursuer
    was in contact during it; ``w`` is :func:`reward_params`; ``previous_error`` the
    pursuer's :func:`slot_distance` before the step (read by version 2 only)."""
    error = formation_error_one(err_r, err_beta, w[W.r0])
    in_slot = math.exp(
        -0.5 * (err_r / w[W.capture_tol_r]) ** 2 - 0.5 * (err_beta / w[W.capture_tol_beta]) ** 2
    )
    effort = w[W.reward_control_weight] * (u0 * u0 + u1 * u1)
    if w[W.reward_version] < 1.5:
        value = (
            -w[W.reward_error_weight] * error
            + w[W.reward_precision_weight] * in_slot
            - effort
            + (w[W.capture_bonus] if completed else 0.0)
            - (w[W.reward_collision_weight] if touched else 0.0)
        )
    else:
        value = (
            w[W.shaping_weight] * (previous_error - slot_distance_one(err_r, err_beta, w[W.r0]))
            - w[W.slot_weight] * (1.0 - in_slot)
            - effort
            + (w[W.capture_reward] if completed else 0.0)
            - (w[W.contact_weight] if touched else 0.0)
        )
    return value, error
