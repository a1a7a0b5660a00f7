"""The colours of the bodies, shared by the pygame renderer and the figures, so that a pursuer
has the same colour in a video and in a plot.

Colours are 8-bit RGB tuples; :func:`to_matplotlib` turns one into matplotlib's 0–1 form.
"""

from __future__ import annotations

PREY = (214, 39, 40)
"""The prey: red, which no pursuer uses."""

PURSUERS = (
    (31, 119, 180),
    (44, 160, 44),
    (148, 103, 189),
    (255, 127, 14),
    (23, 190, 207),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
)
"""Pursuer ``i`` has ``PURSUERS[i % 8]`` (matplotlib's tab10 without its red)."""


def pursuer(index: int) -> tuple[int, int, int]:
    """The colour of pursuer ``index``."""
    return PURSUERS[index % len(PURSUERS)]


def to_matplotlib(rgb: tuple[int, int, int]) -> tuple[float, float, float]:
    """``rgb`` as matplotlib's floats in ``[0, 1]``."""
    return tuple(channel / 255.0 for channel in rgb)
