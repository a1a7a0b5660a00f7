"""The prey's escape behaviours (section IV): straight, reactive (eq. 26) and random turns.

The prey runs at constant speed and steers with a turn rate ``omega_p``; every behaviour's
``omega_p`` is bounded by ``prey_omega_max``. Randomness comes in as arrays of uniforms, so the
functions stay pure.

The model: docs/model.md, "The prey".
"""

from __future__ import annotations

import math

import numpy as np

from hunting_env.compiled import njit
from hunting_env.dynamics import THETA, X, Y, clip_one, wrap_angle, wrap_angle_one
from hunting_env.noise import counter_uniform_one
from hunting_env.relative import R_EPS

BASE_PREY_MODES = ("straight", "reactive", "reactive_noisy", "random")
"""The prey's behaviours, in the order of their integer codes: ``straight`` (paper case A),
``reactive`` (eq. 26, paper case B), ``reactive_noisy`` (eq. 26 plus random turn
disturbances), ``random`` (random piecewise-constant turns). A behaviour is written here
alone: its name, its code, and its turn rate in :func:`prey_turn_rate` and
:func:`prey_turn_rate_one`; the configuration and a ``mixed`` episode's draw take the list
from here."""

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


# --- scalar forms, for the compiled step (kernels.py) ------------------------------------------


@njit
def random_turn_one(turn, mode, key, step, switch_probability, turn_rate):
    """:func:`update_random_turn` for one episode whose behaviour code is ``mode``, with its
    uniforms from its noise key and step (streams 0 and 1, as ``sim.transition`` draws them):
    only the behaviours the random-turn process drives redraw the turn."""
    if mode == REACTIVE_NOISY or mode == RANDOM:
        if counter_uniform_one(key, step, 0) < switch_probability:
            return turn_rate * (2.0 * counter_uniform_one(key, step, 1) - 1.0)
    return turn


@njit
def prey_turn_rate_one(bodies, n, mode, random_turn, k_omega, omega_max):
    """:func:`prey_turn_rate` for one episode's ``bodies (n + 1, 4)``, the prey last."""
    omega = 0.0
    if mode == REACTIVE or mode == REACTIVE_NOISY:  # eq. 26
        sx = 0.0
        sy = 0.0
        for i in range(n):
            dx = bodies[n, X] - bodies[i, X]
            dy = bodies[n, Y] - bodies[i, Y]
            weight = 1.0 / max(dx * dx + dy * dy, R_EPS * R_EPS)
            sx += dx * weight
            sy += dy * weight
        omega = k_omega * wrap_angle_one(math.atan2(sy, sx) - bodies[n, THETA])
    if mode == REACTIVE_NOISY or mode == RANDOM:
        omega = omega + random_turn
    return clip_one(omega, -omega_max, omega_max)
