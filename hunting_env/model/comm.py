"""The communication graph: which pursuers hear which (``comm_graph``, docs/model.md,
"Communication").

The team terms of the observation (``TEAM_ERR_R``, ``TEAM_ERR_BETA``) are sums over the
pursuers ``i`` hears, itself included, over ``n``: with everyone heard (``"all"``, the default and
the paper's) they are the team means, and the cooperative law's ``lambda3 sum_j e_j1`` (eq. 23),
rebuilt from them, is the paper's; on another graph the law sums only what its pursuer hears.

- ``all``: everyone hears everyone.
- ``ring``: pursuer ``i`` hears ``i - 1`` and ``i + 1`` (mod ``n``), by index.
- ``disk``: pursuers hear each other within ``comm_radius`` metres (measured after each step).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hunting_env.model.compiled import njit
from hunting_env.model.dynamics import X, Y

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig

COMM_GRAPHS = ("all", "ring", "disk")
"""Who hears whom (``comm_graph``): everyone; pursuers ``i - 1`` and ``i + 1`` (mod ``n``);
pursuers within ``comm_radius``."""

ALL, RING, DISK = range(len(COMM_GRAPHS))
"""The graphs' codes, as the compiled step reads them (``COMM_GRAPHS`` order)."""


def graph_code(cfg: HuntingConfig) -> int:
    """The code of ``cfg.comm_graph``."""
    return COMM_GRAPHS.index(cfg.comm_graph)


def adjacency(pursuers: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """``(B, n, n)`` bool: ``[b, i, j]`` when pursuer ``i`` hears ``j`` (itself included), for
    pursuers ``(B, n, 4)``."""
    batch, n = pursuers.shape[:2]
    if cfg.comm_graph == "all":
        return np.ones((batch, n, n), dtype=bool)
    if cfg.comm_graph == "ring":
        offset = (np.arange(n)[None, :] - np.arange(n)[:, None]) % n
        ring = (offset == 0) | (offset == 1) | (offset == n - 1)
        return np.broadcast_to(ring, (batch, n, n)).copy()
    dx = pursuers[:, :, None, X] - pursuers[:, None, :, X]
    dy = pursuers[:, :, None, Y] - pursuers[:, None, :, Y]
    return np.hypot(dx, dy) <= cfg.comm_radius


@njit
def hears_one(i, j, n, code, radius, body):
    """:func:`adjacency` for one pair of pursuers ``i``, ``j`` of ``body (n + 1, 4)``."""
    if code == ALL or i == j:
        return True
    if code == RING:
        offset = (j - i) % n
        return offset == 1 or offset == n - 1
    dx = body[i, X] - body[j, X]
    dy = body[i, Y] - body[j, Y]
    return np.hypot(dx, dy) <= radius
