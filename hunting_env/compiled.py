"""The compiler of the scalar forms: numba's ``njit`` where the ``fast`` extra is installed.

Each part of the model (``dynamics``, ``noise``, ``prey``, ``relative``, ``sim``,
``observation``, ``reward``) keeps its numpy form and, beside it, a scalar form decorated with
:func:`njit`, which ``kernels.step_kernel`` calls for one body or one pursuer at a time. The two
forms share their constants and are tested equal in the model's own tests. Without numba the
scalar forms stay plain Python (slow, but still the same functions) and ``BatchedHunting`` takes
the numpy path.
"""

from __future__ import annotations

try:
    import numba
except ImportError:  # the numpy path is used
    numba = None

AVAILABLE = numba is not None
"""Whether numba is installed (the ``fast`` extra)."""


def njit(function):
    """``numba.njit`` (cached, no fast-math: the numpy path is the reference) or, without
    numba, the function itself."""
    if numba is None:
        return function
    return numba.njit(cache=True, fastmath=False, nogil=True)(function)
