"""Unicycle ("car-like") dynamics with acceleration, turn-rate and speed limits (eqs. 4–7).

A body's state is the last axis ``(x, y, theta, v)`` of an array of any leading shape; the
control ``(a, omega)`` is held over the step. The functions are pure: they return new arrays.

Integration scheme
------------------
Classical RK4 over one step of length ``h``. Because ``theta`` and ``v`` do not depend on the
position, RK4 integrates them exactly (``theta(t) = theta0 + omega t``, ``v(t) = v0 + a t``)
and reduces, for the position, to Simpson's rule on ``v(t) (cos theta(t), sin theta(t))`` at
``t = 0, h/2, h``. The speed limits are applied to the exact ``v(t)``: ``v`` is clipped to
``[v_min, v_max]``, so a body that reaches a limit stops accelerating there, and the effective
acceleration ``(v(h) - v0) / h`` is what the step reports.

The model: docs/model.md, "Bodies and dynamics".
"""

from __future__ import annotations

import math

import numpy as np

from hunting_env.model.compiled import njit

X, Y, THETA, V = 0, 1, 2, 3
"""Columns of a body's state."""
STATE_DIM = 4


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Wrap angles to ``(-pi, pi]``."""
    return np.pi - np.remainder(np.pi - angle, 2.0 * np.pi)


def integrate_unicycle(
    bodies: np.ndarray,
    accel: np.ndarray,
    omega: np.ndarray,
    h: float,
    v_min: np.ndarray | float,
    v_max: np.ndarray | float,
) -> tuple[np.ndarray, np.ndarray]:
    """Advance unicycles by one RK4 step of length ``h`` with the controls held.

    Args:
        bodies: ``(..., 4)`` states ``(x, y, theta, v)``.
        accel: ``(...)`` accelerations ``a`` (already within their bound).
        omega: ``(...)`` turn rates ``omega`` (already within their bound).
        h: step length in seconds.
        v_min, v_max: speed limits, broadcastable to ``(...)``.

    Returns:
        The new states ``(..., 4)`` with headings wrapped to ``(-pi, pi]``, and the effective
        accelerations ``(...)`` after the speed limits.
    """
    x, y, theta, v = bodies[..., X], bodies[..., Y], bodies[..., THETA], bodies[..., V]
    theta_mid = theta + 0.5 * h * omega
    theta_end = theta + h * omega
    v_mid = np.clip(v + 0.5 * h * accel, v_min, v_max)
    v_end = np.clip(v + h * accel, v_min, v_max)
    # Simpson's rule on the exact v(t), theta(t): RK4 for this system.
    dx = (h / 6.0) * (
        v * np.cos(theta) + 4.0 * v_mid * np.cos(theta_mid) + v_end * np.cos(theta_end)
    )
    dy = (h / 6.0) * (
        v * np.sin(theta) + 4.0 * v_mid * np.sin(theta_mid) + v_end * np.sin(theta_end)
    )
    new = np.empty_like(bodies)
    new[..., X] = x + dx
    new[..., Y] = y + dy
    new[..., THETA] = wrap_angle(theta_end)
    new[..., V] = v_end
    return new, (v_end - v) / h


# --- scalar forms, for the compiled step (core/compiled_step.py) ----------------------------------

_PI = math.pi
_TWO_PI = 2.0 * math.pi


@njit
def wrap_angle_one(angle):
    """:func:`wrap_angle` of one angle."""
    return _PI - np.remainder(_PI - angle, _TWO_PI)


@njit
def clip_one(x, lo, hi):
    """``np.clip`` of one number."""
    return lo if x < lo else (hi if x > hi else x)


@njit
def integrate_unicycle_one(x, y, theta, v, a, w, h, v_min, v_max):
    """:func:`integrate_unicycle` for one body: the new ``(x, y, theta, v)``, the effective
    acceleration, and the cosine and sine of the new heading.

    The same Simpson's rule on the exact ``v(t)``, ``theta(t)``; the headings at ``h/2`` and
    ``h`` come from angle-sum identities, so that only two sines and cosines are taken.
    """
    cos0, sin0 = math.cos(theta), math.sin(theta)
    half = 0.5 * h * w
    cos_d, sin_d = math.cos(half), math.sin(half)
    cos_mid = cos0 * cos_d - sin0 * sin_d
    sin_mid = sin0 * cos_d + cos0 * sin_d
    cos_end = cos_mid * cos_d - sin_mid * sin_d
    sin_end = sin_mid * cos_d + cos_mid * sin_d
    v_mid = clip_one(v + 0.5 * h * a, v_min, v_max)
    v_end = clip_one(v + h * a, v_min, v_max)
    dx = (h / 6.0) * (v * cos0 + 4.0 * v_mid * cos_mid + v_end * cos_end)
    dy = (h / 6.0) * (v * sin0 + 4.0 * v_mid * sin_mid + v_end * sin_end)
    new_theta = wrap_angle_one(theta + h * w)
    return x + dx, y + dy, new_theta, v_end, (v_end - v) / h, cos_end, sin_end
