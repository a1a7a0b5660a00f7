"""Counter-based random numbers for the noise inside an episode.

Each episode draws one 64-bit key at reset from its own generator; the uniforms it needs at step
``k`` are a hash of ``(key, k, stream)``. An episode's noise therefore depends on its key alone,
not on how many other episodes share the batch or in which order they are stepped: the same
seeded episode is the same whether it runs alone in a ``ParallelEnv`` or in a slot of a large
batch. The hash is SplitMix64's finaliser, vectorised with numpy's wrapping ``uint64`` arithmetic.

A random quantity drawn at reset that was added after version 0 takes its uniforms from
:func:`start_uniforms`: a stream of the episode's key of its own, named after the quantity, so
that adding one leaves every other draw of every seeded episode as it was. (The version-0
quantities come from the episode's generator, in the layout of ``sim.draws_per_episode``.)
"""

from __future__ import annotations

import zlib

import numpy as np

from hunting_env.model.compiled import njit

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)
_STREAM = np.uint64(0xD1B54A32D192ED03)
_TO_UNIT = 1.0 / float(1 << 53)


def _splitmix64(z: np.ndarray) -> np.ndarray:
    z = (z ^ (z >> np.uint64(30))) * _MIX1
    z = (z ^ (z >> np.uint64(27))) * _MIX2
    return z ^ (z >> np.uint64(31))


def counter_uniform(key: np.ndarray, counter: np.ndarray, stream: int) -> np.ndarray:
    """Uniforms in ``[0, 1)``, one per episode, from ``uint64`` keys and integer counters."""
    with np.errstate(over="ignore"):
        z = key + (counter.astype(np.uint64) + np.uint64(1)) * _GOLDEN
        z = z + np.uint64(stream) * _STREAM
        bits = _splitmix64(z) >> np.uint64(11)
    return bits.astype(np.float64) * _TO_UNIT


def named_stream(name: str) -> int:
    """The stream number of the quantity ``name``: from ``2**32`` up, clear of the streams
    ``0, 1, ...`` that the noise inside an episode uses."""
    return (1 << 32) + zlib.crc32(name.encode())


def start_uniforms(keys: np.ndarray, name: str, count: int) -> np.ndarray:
    """``(B, count)`` uniforms in ``[0, 1)`` for the reset-time quantity ``name`` of episodes
    with noise keys ``keys (B,)``: a function of the key and the name alone."""
    counters = np.arange(count, dtype=np.uint64)
    keys = np.asarray(keys, dtype=np.uint64)
    return counter_uniform(keys[:, None], counters[None, :], named_stream(name))


_ONE = np.uint64(1)
_S30, _S27, _S31, _S11 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(11)


@njit
def counter_uniform_one(key, counter, stream):
    """:func:`counter_uniform` for one ``uint64`` key and counter: the compiled step's form."""
    z = key + (np.uint64(counter) + _ONE) * _GOLDEN + np.uint64(stream) * _STREAM
    z = (z ^ (z >> _S30)) * _MIX1
    z = (z ^ (z >> _S27)) * _MIX2
    z = z ^ (z >> _S31)
    return float(z >> _S11) * _TO_UNIT
