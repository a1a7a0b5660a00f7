"""The global state for centralised critics (``BatchedHunting.global_state``, the PettingZoo
``state()``): every pursuer's observation, the prey's turn rate and, on a communication graph
other than all-to-all, who hears whom (``comm.adjacency``, row by row)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hunting_env.model.comm import adjacency

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig


def global_state(obs: np.ndarray, bodies: np.ndarray, turn: np.ndarray, cfg: HuntingConfig):
    """``(B, state size)`` float32 from observations ``(B, n, d)``, the bodies ``(B, n + 1,
    4)`` and the prey's turn rate ``(B,)`` (over its bound; 0 when the bound is 0)."""
    batch = obs.shape[0]
    turn = np.clip(turn / max(cfg.prey_omega_max, 1e-12), -1.0, 1.0)[:, None]
    parts = [obs.reshape(batch, -1), turn]
    if cfg.comm_graph != "all":
        parts.append(adjacency(bodies[:, :-1], cfg).reshape(batch, -1))
    return np.concatenate(parts, axis=1).astype(np.float32)


def global_state_bounds(obs_low: np.ndarray, obs_high: np.ndarray, cfg: HuntingConfig):
    """Bounds of :func:`global_state`, one array each, for observation bounds ``(d,)``."""
    n = cfg.n_pursuers
    graph = n * n if cfg.comm_graph != "all" else 0
    low = np.concatenate([np.tile(obs_low, n), [-1.0], np.zeros(graph)])
    high = np.concatenate([np.tile(obs_high, n), [1.0], np.ones(graph)])
    return low.astype(np.float32), high.astype(np.float32)
