"""The observed world: the nearest obstacles, the nearest wall, and a mixed team's limits.

These fields follow the fields of the observation version (``hunting_env.observe.observation``),
only when the configuration has what they describe, so every other task observes what it always
did. Each is named; read them by name (``obs[..., obs_fields(cfg).index("OBSTACLE_0_DISTANCE")]``).

=============================  =====================================================  ======
name                           meaning                                                range
=============================  =====================================================  ======
``OBSTACLE_k_DISTANCE``        distance from the pursuer to the ``k``-th nearest      [0, 1]
                               obstacle's surface over ``obstacle_sensing_range``
``OBSTACLE_k_SIN``, ``_COS``   its centre's bearing from the pursuer's heading        [-1, 1]
``WALL_DISTANCE``              distance to the nearest wall over the sensing range    [0, 1]
``WALL_SIN``, ``WALL_COS``     the bearing of that wall's outward normal              [-1, 1]
``A_MAX``, ``OMEGA_MAX``,      the pursuer's own limit over the team's largest        [0, 1]
``V_MAX``
=============================  =====================================================  ======

Obstacles: ``k = 0 .. obs_obstacles - 1``, nearest first (ties by index). Nothing within range
(or fewer obstacles than ``obs_obstacles``) reads as distance 1 at bearing 0 (sin 0, cos 1). The
wall fields are there in an arena (``arena_half_width > 0``), the limits in a mixed team (a limit
given per pursuer).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hunting_env.model.compiled import njit
from hunting_env.model.dynamics import THETA, X, Y
from hunting_env.model.world import WALL_NORMALS

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig

LIMIT_FIELDS = ("A_MAX", "OMEGA_MAX", "V_MAX")


def has_world_fields(cfg: HuntingConfig) -> bool:
    """Whether ``cfg`` observes any of :func:`world_fields` (without building their names,
    which ``extension.extend`` would do at every step)."""
    return cfg.obs_obstacles > 0 or cfg.arena_half_width > 0.0 or cfg.is_mixed_team


def world_fields(cfg: HuntingConfig) -> tuple[str, ...]:
    """The names of the world's fields under ``cfg``, in order (empty by default)."""
    names: list[str] = []
    for k in range(cfg.obs_obstacles):
        names += [f"OBSTACLE_{k}_DISTANCE", f"OBSTACLE_{k}_SIN", f"OBSTACLE_{k}_COS"]
    if cfg.arena_half_width > 0.0:
        names += ["WALL_DISTANCE", "WALL_SIN", "WALL_COS"]
    if cfg.is_mixed_team:
        names += list(LIMIT_FIELDS)
    return tuple(names)


def sensed_fields(cfg: HuntingConfig) -> int:
    """How many of :func:`world_fields` the step computes from the state (obstacles and wall;
    the limits are constants of the task)."""
    return 3 * cfg.obs_obstacles + (3 if cfg.arena_half_width > 0.0 else 0)


def world_bounds(cfg: HuntingConfig) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of :func:`world_fields`: ``[0, 1]`` for distances and limits, else ``[-1, 1]``."""
    names = world_fields(cfg)
    low = np.array([-1.0 if name.endswith(("_SIN", "_COS")) else 0.0 for name in names])
    return low.astype(np.float32), np.ones(len(names), dtype=np.float32)


def team_limits(cfg: HuntingConfig) -> np.ndarray:
    """``(n, 3)`` float32: each pursuer's limits over the team's largest (the limit fields)."""
    limits = cfg.pursuer_limits
    return (limits / limits.max(axis=0)).astype(np.float32)


def observe_world(pursuers: np.ndarray, obstacles: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """The sensed world fields ``(B, n, sensed_fields(cfg))`` float32 for pursuers
    ``(B, n, 4)`` and obstacles ``(B, K, 3)``."""
    batch, n = pursuers.shape[:2]
    out = np.empty((batch, n, sensed_fields(cfg)), dtype=np.float32)
    reach = cfg.obstacle_sensing_range
    theta = pursuers[..., THETA]
    k = cfg.obs_obstacles
    if k:
        dx = obstacles[:, None, :, 0] - pursuers[..., X, None]  # (B, n, K)
        dy = obstacles[:, None, :, 1] - pursuers[..., Y, None]
        surface = np.hypot(dx, dy) - obstacles[:, None, :, 2]
        order = np.argsort(surface, axis=-1, kind="stable")
        for slot in range(k):
            if slot < obstacles.shape[1]:
                pick = order[..., slot, None]
                gap = np.take_along_axis(surface, pick, -1)[..., 0]
                bearing = (
                    np.arctan2(
                        np.take_along_axis(dy, pick, -1)[..., 0],
                        np.take_along_axis(dx, pick, -1)[..., 0],
                    )
                    - theta
                )
                seen = gap < reach
            else:
                gap = bearing = np.zeros((batch, n))
                seen = np.zeros((batch, n), dtype=bool)
            out[..., 3 * slot] = np.where(seen, np.clip(gap, 0.0, reach) / reach, 1.0)
            out[..., 3 * slot + 1] = np.where(seen, np.sin(bearing), 0.0)
            out[..., 3 * slot + 2] = np.where(seen, np.cos(bearing), 1.0)
    if cfg.arena_half_width > 0.0:
        half = cfg.arena_half_width
        gaps = np.stack([half - pursuers[..., X], half + pursuers[..., X],
                         half - pursuers[..., Y], half + pursuers[..., Y]], axis=-1)  # fmt: skip
        wall = np.argmin(gaps, axis=-1)
        gap = np.take_along_axis(gaps, wall[..., None], -1)[..., 0]
        nx, ny = np.array(WALL_NORMALS)[wall].transpose(2, 0, 1)
        seen = gap < reach
        base = 3 * k
        cos_t, sin_t = np.cos(theta), np.sin(theta)
        out[..., base] = np.where(seen, np.clip(gap, 0.0, reach) / reach, 1.0)
        out[..., base + 1] = np.where(seen, ny * cos_t - nx * sin_t, 0.0)  # sin(normal - theta)
        out[..., base + 2] = np.where(seen, nx * cos_t + ny * sin_t, 1.0)
    return out


# --- scalar form, for the compiled step (core/compiled_step.py) -----------------------------------


@njit
def observe_world_one(
    out, body, n, obstacles, k, half_width, reach, nearest, heading_cos, heading_sin
):
    """:func:`observe_world` of one episode into ``out (n, sensed_fields)``, given the cosines
    and sines of the pursuers' headings ``(n,)`` (which the integrator returns); ``nearest
    (2, k)`` is scratch space. One pass over the obstacles in range keeps the ``k`` nearest
    in order (ties by index, as a stable sort), and bearings come from unit vectors, so no
    angle is taken."""
    count = obstacles.shape[0]
    for i in range(n):
        x, y = body[i, X], body[i, Y]
        cos_t, sin_t = heading_cos[i], heading_sin[i]
        if k > 0:
            kept = 0
            for o in range(count):
                dx, dy = obstacles[o, 0] - x, obstacles[o, 1] - y
                if dx * dx + dy * dy >= (reach + obstacles[o, 2]) ** 2:
                    continue  # out of range: observed as absent, whatever its rank
                gap = math.sqrt(dx * dx + dy * dy) - obstacles[o, 2]
                if kept == k and gap >= nearest[0, k - 1]:
                    continue
                slot = kept if kept < k else k - 1
                while slot > 0 and gap < nearest[0, slot - 1]:  # insertion, stable
                    nearest[0, slot], nearest[1, slot] = nearest[0, slot - 1], nearest[1, slot - 1]
                    slot -= 1
                nearest[0, slot], nearest[1, slot] = gap, o
                kept = min(kept + 1, k)
            for slot in range(k):
                base = 3 * slot
                out[i, base], out[i, base + 1], out[i, base + 2] = 1.0, 0.0, 1.0
                if slot < kept:
                    o = int(nearest[1, slot])
                    dx, dy = obstacles[o, 0] - x, obstacles[o, 1] - y
                    norm = math.sqrt(dx * dx + dy * dy)
                    ux, uy = (dx / norm, dy / norm) if norm > 0.0 else (1.0, 0.0)
                    out[i, base] = min(max(nearest[0, slot], 0.0), reach) / reach
                    out[i, base + 1] = uy * cos_t - ux * sin_t
                    out[i, base + 2] = ux * cos_t + uy * sin_t
        if half_width > 0.0:
            walls = (half_width - x, half_width + x, half_width - y, half_width + y)
            wall = 0
            for w in range(1, 4):
                if walls[w] < walls[wall]:
                    wall = w
            gap = walls[wall]
            base = 3 * k
            out[i, base], out[i, base + 1], out[i, base + 2] = 1.0, 0.0, 1.0
            if gap < reach:
                nx, ny = WALL_NORMALS[wall]
                out[i, base] = min(max(gap, 0.0), reach) / reach
                out[i, base + 1] = ny * cos_t - nx * sin_t
                out[i, base + 2] = nx * cos_t + ny * sin_t
