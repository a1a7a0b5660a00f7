"""The compiler of the scalar forms: numba's ``njit`` where the ``fast`` extra is installed.

Each part of the model (``dynamics``, ``noise``, ``prey``, ``relative``, ``sim``,
``observation``, ``reward``) keeps its numpy form and, beside it, a scalar form decorated with
:func:`njit`, which ``core.compiled_step.step_kernel`` calls for one body or one pursuer at a time.
The two forms share their constants and are tested equal in the model's own tests. Without numba the
scalar forms stay plain Python (slow, but still the same functions) and ``BatchedHunting`` takes
the numpy path.

The on-disk cache. numba invalidates a cached function when its own file changes, not when a
function or a constant it takes from another module does: after an edit to ``reward.py``, the
cached step of ``core/compiled_step.py`` would still run the old reward (or read its packed
parameters at the old offsets). So every cached function of the package is cached in a folder named
after a hash of all the package's modules, ``hunting_env/__pycache__/numba-<hash>`` (under
``NUMBA_CACHE_DIR`` when that is set): any edit to the package compiles afresh, once.
"""

from __future__ import annotations

import hashlib
import os
from collections import namedtuple
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

try:
    import numba
except ImportError:  # the numpy path is used
    numba = None

AVAILABLE = numba is not None
"""Whether numba is installed (the ``fast`` extra)."""


PACKAGE_DIR = Path(__file__).resolve().parents[1]
"""The ``hunting_env`` package's folder (this module is in its ``model`` layer)."""


def package_fingerprint() -> str:
    """A hash of the sources of every module of the package (``hunting_env/**/*.py``): the
    compiled step of ``core`` calls the scalar forms of ``model`` and ``observe``."""
    digest = hashlib.sha256()
    for source in sorted(PACKAGE_DIR.rglob("*.py")):
        digest.update(source.relative_to(PACKAGE_DIR).as_posix().encode())
        digest.update(source.read_bytes())
    return digest.hexdigest()[:16]


def cache_dir() -> Path:
    """Where the package's compiled functions are cached: one folder per
    :func:`package_fingerprint`."""
    root = os.environ.get("NUMBA_CACHE_DIR")
    base = Path(root) / "hunting_env" if root else PACKAGE_DIR / "__pycache__"
    return base / f"numba-{package_fingerprint()}"


_CACHE_DIR = str(cache_dir()) if numba is not None else ""


def njit(function, *, cache=True, inline=False):
    """``numba.njit`` (cached on disk in :func:`cache_dir` unless ``cache=False``; no fast-math:
    the numpy path is the reference) or, without numba, the function itself.

    Functions built at run time (closures over other compiled functions) should pass
    ``cache=False``: numba cannot find them in its cache again and would only add files.
    ``inline=True`` has numba inline the function into its compiled callers (the parts of a
    loop that runs once per episode, where a call's arguments would cost more than the work).
    """
    if numba is None:
        return function
    options = {"inline": "always"} if inline else {}
    compile_ = numba.njit(cache=cache, fastmath=False, nogil=True, error_model="numpy", **options)
    if not cache:
        return compile_(function)
    # numba picks a function's cache folder when it is decorated, from its CACHE_DIR setting;
    # the setting is restored at once, so that nothing else in the process caches here.
    saved = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = _CACHE_DIR
    try:
        return compile_(function)
    finally:
        numba.config.CACHE_DIR = saved


def inlined(function):
    """:func:`njit` with ``inline=True``: a part of a compiled loop, inlined where it is called."""
    return njit(function, inline=True)


def field_positions(typename: str, names: Sequence[str]):
    """A namedtuple of the positions of ``names`` in an array packed in that order, so that
    compiled code reads ``p[POSITIONS.dt]`` (numba takes a global namedtuple as a constant)."""
    return namedtuple(typename, names)(*range(len(names)))


def pack(source: Any, names: Sequence[str]) -> np.ndarray:
    """The float array ``[source.<name> for name in names]``: what the compiled step reads."""
    return np.array([float(getattr(source, name)) for name in names])
