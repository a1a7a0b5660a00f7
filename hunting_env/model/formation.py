"""Formation slots ``phi_i`` on the desired circle and their assignment to pursuers (eq. 1).

Pursuer ``i`` is in its slot when ``beta_i = phi_i`` and ``r_i = r0``, i.e. at
``p_prey - r0 (cos phi_i, sin phi_i)``. The slots are ``phi_0 + 2 pi k / n``.

The model: docs/model.md, "The desired encirclement".
"""

from __future__ import annotations

import numpy as np

from hunting_env.model.dynamics import wrap_angle


def slot_angles(n: int, offset: float) -> np.ndarray:
    """The ``n`` slot bearings ``offset + 2 pi k / n``, wrapped, shape ``(n,)``."""
    return wrap_angle(offset + 2.0 * np.pi * np.arange(n) / n)


def assign_slots(beta: np.ndarray, n: int, offset: float, mode: str) -> np.ndarray:
    """The slot bearing of each pursuer, ``(B, n)``, from its line of sight ``beta (B, n)``.

    ``fixed`` gives pursuer ``i`` slot ``i``. ``nearest`` gives the assignment that minimises
    the total angular travel ``sum_i |wrap(beta_i - phi_i)|``: with equally spaced slots an
    optimal assignment keeps the pursuers' cyclic order, so only the ``n`` cyclic shifts of the
    sorted order need comparing (``O(n^2)``, not ``n!``).
    """
    slots = slot_angles(n, offset)
    batch = beta.shape[0]
    if mode == "fixed":
        return np.broadcast_to(slots, (batch, n)).copy()
    order = np.argsort(wrap_angle(beta - offset), axis=1, kind="stable")
    sorted_beta = np.take_along_axis(beta, order, axis=1)
    shifts = (np.arange(n)[:, None] + np.arange(n)[None, :]) % n  # (shift, rank) -> slot index
    travel = np.abs(wrap_angle(sorted_beta[:, None, :] - slots[shifts][None, :, :])).sum(axis=2)
    best = np.argmin(travel, axis=1)
    sorted_slots = slots[shifts[best]]  # (B, n), slot of each rank
    assigned = np.empty_like(beta)
    np.put_along_axis(assigned, order, sorted_slots, axis=1)
    return assigned
