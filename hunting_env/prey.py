"""The prey's escape behaviours (section IV): straight, reactive (eq. 26) and random turns.

The prey runs at constant speed and steers with a turn rate ``omega_p``; every behaviour's
``omega_p`` is bounded by ``prey_omega_max``. Randomness comes in as arrays of uniforms, so the
functions stay pure.

The model: docs/model.md, "The prey".
"""

from __future__ import annotations

import numpy as np

from hunting_env.config import BASE_PREY_MODES
from hunting_env.dynamics import THETA, X, Y, wrap_angle
from hunting_env.relative import R_EPS

STRAIGHT, REACTIVE, REACTIVE_NOISY, RANDOM = range(len(BASE_PREY_MODES))
"""Integer codes of the base behaviours, as stored per episode in the simulator state."""

RANDOM_TURN_MODES = frozenset({REACTIVE_NOISY, RANDOM})
"""The behaviours that the random-turn process drives."""


def modes_in(mode: np.ndarray) -> frozenset[int]:
    """The behaviour codes that occur in ``mode (B,)``."""
    counts = np.bincount(np.asarray(mode, dtype=np.int64), minlength=len(BASE_PREY_MODES))
    return frozenset(np.flatnonzero(counts).tolist())


def threat_direction(pursuers: np.ndarray, prey: np.ndarray) -> np.ndarray:
    """``angle(sum_i r_i / r_i^2)`` with ``r_i = p_prey - p_i`` (eq. 26): away from the pursuers,
    weighted by closeness. Shape ``(...)``; ``r_i`` is floored at :data:`R_EPS`."""
    dx = prey[..., None, X] - pursuers[..., X]
    dy = prey[..., None, Y] - pursuers[..., Y]
    weight = 1.0 / np.maximum(dx * dx + dy * dy, R_EPS * R_EPS)
    return np.arctan2((dy * weight).sum(axis=-1), (dx * weight).sum(axis=-1))


def reactive_turn_rate(pursuers: np.ndarray, prey: np.ndarray, k_omega: float) -> np.ndarray:
    """Eq. 26: ``omega_p = K_omega wrap(angle(sum_i r_i / r_i^2) - theta_p)``."""
    return k_omega * wrap_angle(threat_direction(pursuers, prey) - prey[..., THETA])


def update_random_turn(
    turn: np.ndarray,
    u_event: np.ndarray,
    u_value: np.ndarray,
    switch_probability: float,
    turn_rate: float,
) -> np.ndarray:
    """One step of the random-turn process: with probability ``switch_probability`` the turn
    rate is redrawn uniformly from ``[-turn_rate, turn_rate]``; otherwise it is kept."""
    redrawn = turn_rate * (2.0 * u_value - 1.0)
    return np.where(u_event < switch_probability, redrawn, turn)


def prey_turn_rate(
    pursuers: np.ndarray,
    prey: np.ndarray,
    mode: np.ndarray,
    random_turn: np.ndarray,
    k_omega: float,
    omega_max: float,
    uses: frozenset[int],
) -> np.ndarray:
    """The prey's turn rate ``(B,)`` for per-episode behaviour codes ``mode (B,)``.

    ``uses`` is the set of behaviour codes that can occur, so that a batch of straight runners
    does not pay for eq. 26.
    """
    omega = np.zeros(prey.shape[:-1])
    if uses & {REACTIVE, REACTIVE_NOISY}:
        reactive = reactive_turn_rate(pursuers, prey, k_omega)
        omega = np.where((mode == REACTIVE) | (mode == REACTIVE_NOISY), reactive, omega)
    if uses & RANDOM_TURN_MODES:
        omega = np.where((mode == REACTIVE_NOISY) | (mode == RANDOM), omega + random_turn, omega)
    return np.clip(omega, -omega_max, omega_max)
