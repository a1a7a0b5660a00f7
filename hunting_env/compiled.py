"""The compiler of the scalar forms: numba's ``njit`` where the ``fast`` extra is installed.

Each part of the model (``dynamics``, ``noise``, ``prey``, ``relative``, ``sim``,
``observation``, ``reward``) keeps its numpy form and, beside it, a scalar form decorated with
:func:`njit`, which ``kernels.step_kernel`` calls for one body or one pursuer at a time. The two
forms share their constants and are tested equal in the model's own tests. Without numba the
scalar forms stay plain Python (slow, but still the same functions) and ``BatchedHunting`` takes
the numpy path.
"""

from __future__ import annotations

from collections import namedtuple
from collections.abc import Sequence
from typing import Any

import numpy as np

try:
    import numba
except ImportError:  # the numpy path is used
    numba = None

AVAILABLE = numba is not None
"""Whether numba is installed (the ``fast`` extra)."""


def njit(function, *, cache=True):
    """``numba.njit`` (cached on disk unless ``cache=False``; no fast-math: the numpy path is
    the reference) or, without numba, the function itself."""
    if numba is None:
        return function
    return numba.njit(cache=cache, fastmath=False, nogil=True)(function)


def field_positions(typename: str, names: Sequence[str]):
    """A namedtuple of the positions of ``names`` in an array packed in that order, so that
    compiled code reads ``p[POSITIONS.dt]`` (numba takes a global namedtuple as a constant)."""
    return namedtuple(typename, names)(*range(len(names)))


def pack(source: Any, names: Sequence[str]) -> np.ndarray:
    """The float array ``[source.<name> for name in names]``: what the compiled step reads."""
    return np.array([float(getattr(source, name)) for name in names])
