"""Relative kinematics and relative dynamics between each pursuer and the prey (eqs. 2–3, 12–17).

Written once and used by the simulator (observations, rewards, capture) and by the Lyapunov
baselines (which rebuild the same quantities from observations).

The model: docs/model.md, "Relative kinematics" and "Relative dynamics".
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from hunting_env.model.compiled import njit
from hunting_env.model.dynamics import THETA, V, X, Y, wrap_angle, wrap_angle_one

R_EPS = 1e-6
"""Distances below this are treated as this when dividing: the model breaks down at ``r -> 0``."""


class Relative(NamedTuple):
    """Relative kinematics of ``n`` pursuers to one prey, each ``(..., n)``."""

    r: np.ndarray
    """Distance ``r_i = |p_prey - p_i|`` (eq. 2)."""
    beta: np.ndarray
    """Line of sight ``beta_i = atan2(y_p - y_i, x_p - x_i)``, from the pursuer to the prey."""
    r_dot: np.ndarray
    """Range rate ``r_i'`` (eq. 3, first line)."""
    tangential: np.ndarray
    """Tangential relative speed ``r_i beta_i'`` (eq. 3, second line), finite even at ``r = 0``."""
    beta_dot: np.ndarray
    """Line-of-sight rate ``beta_i'``, with ``r`` floored at :data:`R_EPS`."""
    alpha: np.ndarray
    """Heading relative to the line of sight, ``theta_i - beta_i``, wrapped."""


def relative_kinematics(pursuers: np.ndarray, prey: np.ndarray) -> Relative:
    """Eqs. 2–3 for pursuers ``(..., n, 4)`` and a prey ``(..., 4)``."""
    dx = prey[..., None, X] - pursuers[..., X]
    dy = prey[..., None, Y] - pursuers[..., Y]
    r = np.hypot(dx, dy)
    beta = np.arctan2(dy, dx)
    alpha = wrap_angle(pursuers[..., THETA] - beta)
    prey_alpha = prey[..., None, THETA] - beta
    speed = pursuers[..., V]
    prey_speed = prey[..., None, V]
    r_dot = prey_speed * np.cos(prey_alpha) - speed * np.cos(alpha)
    tangential = prey_speed * np.sin(prey_alpha) - speed * np.sin(alpha)
    beta_dot = tangential / np.maximum(r, R_EPS)
    return Relative(r, beta, r_dot, tangential, beta_dot, alpha)


def dynamics_terms(
    r: np.ndarray,
    r_dot: np.ndarray,
    beta_dot: np.ndarray,
    speed: np.ndarray,
    alpha: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The drift ``f_i`` (eq. 12) and input matrix ``B_i`` (eq. 13) of ``[r'', beta'']``.

    ``[r'', beta'']^T = f_i + B_i u_i`` (eq. 14) with ``u_i = (a_i, omega_i)``, assuming a
    non-manoeuvring prey. ``r`` is floored at :data:`R_EPS`.

    Returns:
        ``f`` of shape ``(..., 2)`` and ``B`` of shape ``(..., 2, 2)``.
    """
    r = np.maximum(r, R_EPS)
    cos_a, sin_a = np.cos(alpha), np.sin(alpha)
    f = np.stack([r * beta_dot**2, -2.0 * r_dot * beta_dot / r], axis=-1)
    b = np.stack(
        [
            np.stack([-cos_a, speed * sin_a], axis=-1),
            np.stack([-sin_a / r, -speed * cos_a / r], axis=-1),
        ],
        axis=-2,
    )
    return f, b


def prey_manoeuvre_terms(
    r: np.ndarray,
    prey_speed: np.ndarray,
    prey_alpha: np.ndarray,
    prey_accel: np.ndarray,
    prey_turn_rate: np.ndarray,
) -> np.ndarray:
    """What a manoeuvring prey adds to ``[r'', beta'']``, ``(..., 2)``: eq. 14 assumes it
    adds nothing.

    The prey's acceleration ``a_p e(theta_p) + v_p omega_p e_perp(theta_p)`` resolved along
    the line of sight and across it (divided by ``r``, as in ``beta''``), with
    ``prey_alpha = theta_p - beta_i``. ``r`` is floored at :data:`R_EPS`. With it the
    relative dynamics read ``[r'', beta'']^T = f_i + B_i u_i + g_i``.
    """
    r = np.maximum(r, R_EPS)
    cos_p, sin_p = np.cos(prey_alpha), np.sin(prey_alpha)
    along = prey_accel * cos_p - prey_speed * prey_turn_rate * sin_p
    across = prey_accel * sin_p + prey_speed * prey_turn_rate * cos_p
    return np.stack([along, across / r], axis=-1)


def input_matrix_inverse(r: np.ndarray, speed: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    """``B_i^{-1}`` in closed form, ``(..., 2, 2)``: ``[[-cos, -r sin], [sin / v, -r cos / v]]``
    with arguments ``alpha = theta_i - beta_i``. ``det B_i = v_i / r_i``: the caller must keep
    ``speed`` away from 0 (the baselines regularise it); ``r`` is floored at :data:`R_EPS`."""
    r = np.maximum(r, R_EPS)
    cos_a, sin_a = np.cos(alpha), np.sin(alpha)
    return np.stack(
        [
            np.stack([-cos_a, -r * sin_a], axis=-1),
            np.stack([sin_a / speed, -r * cos_a / speed], axis=-1),
        ],
        axis=-2,
    )


def formation_errors(rel: Relative, slots: np.ndarray, r0: float) -> tuple[np.ndarray, np.ndarray]:
    """``e_i1 = (r_i - r0, wrap(beta_i - phi_i))`` (eq. 17), each ``(..., n)``."""
    return rel.r - r0, wrap_angle(rel.beta - slots)


# --- scalar forms, for the compiled step (core/compiled_step.py) ----------------------------------


@njit
def line_of_sight_one(px, py, x, y):
    """The offsets ``(dx, dy)`` from a pursuer at ``(x, y)`` to the prey at ``(px, py)``, the
    distance ``r_i`` and the line of sight's angle ``beta_i`` (eqs. 2-3)."""
    dx = px - x
    dy = py - y
    return dx, dy, math.hypot(dx, dy), math.atan2(dy, dx)


@njit
def relative_kinematics_one(px, py, cos_p, sin_p, prey_speed, x, y, theta, speed, cos_t, sin_t):
    """:func:`relative_kinematics` of one pursuer ``(x, y, theta, speed)`` to the prey at
    ``(px, py)``, given the cosines and sines of both headings (which the integrator returns):
    ``r, beta, r_dot, tangential, beta_dot, alpha`` and the cosine and sine of ``alpha``."""
    dx, dy, r, beta = line_of_sight_one(px, py, x, y)
    # cos and sin of the line of sight from the offsets (atan2(0, 0) = 0 on top of the prey)
    cos_b, sin_b = (dx / r, dy / r) if r > 0.0 else (1.0, 0.0)
    cos_a, sin_a = cos_t * cos_b + sin_t * sin_b, sin_t * cos_b - cos_t * sin_b
    r_dot = prey_speed * (cos_p * cos_b + sin_p * sin_b) - speed * cos_a
    tangential = prey_speed * (sin_p * cos_b - cos_p * sin_b) - speed * sin_a
    beta_dot = tangential / max(r, R_EPS)
    return r, beta, r_dot, tangential, beta_dot, wrap_angle_one(theta - beta), cos_a, sin_a


@njit
def formation_errors_one(r, beta, slot, r0):
    """:func:`formation_errors` of one pursuer."""
    return r - r0, wrap_angle_one(beta - slot)
