"""The world around the hunt: static circular obstacles, a square arena's walls, and contacts.

Everything here is off by default (``obstacle_count=0``, ``arena_half_width=0``,
``robot_radius=0``), and then nothing here runs. The model: docs/model.md, "The world".

- **Placement** (:func:`place_obstacles`), at every reset, from the episode's own noise key
  (``noise.start_uniforms(keys, "obstacles", ...)``): centres uniform in the square of half-width
  ``obstacle_spread`` around the prey's start (or anywhere in the arena), radii uniform in
  ``[obstacle_radius_min, obstacle_radius_max]``. A candidate is kept only if its disk, grown by
  a robot's radius (the *padded* disk), is clear of every robot by :data:`CLEARANCE`, of the
  desired circle around the prey, of the walls and of the padded disks placed before it. Each
  obstacle gets :data:`PLACEMENT_TRIES` candidates; one that finds no room is left out (placed
  at :data:`ABSENT_AT` with radius 0, where nothing ever meets it).
- **Contacts** (:func:`resolve_contacts`), after every integration substep, for every body:
  *slide*. Pursuers closer than two radii are pushed apart equally along the line between them;
  positions are then clamped inside the walls; a body inside a padded disk is projected onto
  its rim. Headings and speeds are kept, so the motion into a surface is lost and the motion
  along it goes on. Because padded disks are disjoint and clear of the walls, the last two
  corrections never undo each other: no body ends a step inside an obstacle or a wall.
- **The prey's avoidance** (:func:`threat_points`): the nearest point of every obstacle and
  wall within ``prey_avoid_range`` of the prey is handed to the prey's behaviour as one more
  pursuer, so eq. 26's sum ``sum_i r_i / |r_i|^2`` also pushes it away from them. A point out of
  range sits on the prey itself, where it adds exactly nothing to that sum.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hunting_env.model.compiled import njit
from hunting_env.model.dynamics import X, Y
from hunting_env.model.noise import start_uniforms

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig

PLACEMENT_TRIES = 64
"""Candidates drawn per obstacle at reset."""
CLEARANCE = 0.5
"""Free space (m) kept at reset between a padded obstacle and a robot, a wall or another
padded obstacle."""
ABSENT_AT = 1e12
"""Where an obstacle that found no room is put (with radius 0): beyond every range."""
WALL_NORMALS = ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0))
"""The outward direction of the walls ``x = +L``, ``x = -L``, ``y = +L``, ``y = -L``."""


def threat_count(cfg: HuntingConfig, obstacles: int) -> int:
    """How many points :func:`threat_points` adds to the prey's view: one per obstacle (of
    ``obstacles``), and four walls in an arena; 0 when the prey does not avoid
    (``prey_avoid_range=0``)."""
    return threat_count_one(obstacles, cfg.arena_half_width, cfg.prey_avoid_range)


@njit
def threat_count_one(obstacles, half_width, reach):
    """:func:`threat_count` from the obstacle count, the arena's half-width and the range."""
    if reach <= 0.0:
        return 0
    return obstacles + (4 if half_width > 0.0 else 0)


def place_obstacles(cfg: HuntingConfig, bodies: np.ndarray, keys: np.ndarray) -> np.ndarray:
    """The obstacles ``(B, obstacle_count, 3)`` (``x, y, radius``) of ``B`` new episodes whose
    bodies ``(B, n + 1, 4)`` are placed, from their noise keys ``(B,)``."""
    batch, count = bodies.shape[0], cfg.obstacle_count
    obstacles = np.zeros((batch, count, 3))
    obstacles[..., :2] = ABSENT_AT
    if count == 0:
        return obstacles
    uniforms = start_uniforms(keys, "obstacles", count * PLACEMENT_TRIES * 3)
    uniforms = uniforms.reshape(batch, count, PLACEMENT_TRIES, 3)
    rr = cfg.robot_radius
    prey = bodies[:, -1, :2]
    radius = (
        cfg.obstacle_radius_min
        + (cfg.obstacle_radius_max - cfg.obstacle_radius_min) * uniforms[..., 2]
    )
    if cfg.arena_half_width > 0.0:
        # the padded disk and its clearance inside the walls' reach
        half = cfg.arena_half_width - radius - 2.0 * rr - CLEARANCE
        centre = np.zeros((batch, 1, 1, 2))
    else:
        half = np.full_like(radius, cfg.obstacle_spread)
        centre = prey[:, None, None, :]
    xy = centre + half[..., None] * (2.0 * uniforms[..., :2] - 1.0)
    for k in range(count):
        cx, cy, rk = xy[:, k, :, 0], xy[:, k, :, 1], radius[:, k]  # (B, tries)
        ok = half[:, k] > 0.0
        for body in range(bodies.shape[1]):
            gap = np.hypot(cx - bodies[:, body, None, X], cy - bodies[:, body, None, Y])
            ok &= gap >= rk + 2.0 * rr + CLEARANCE
        ok &= np.hypot(cx - prey[:, None, 0], cy - prey[:, None, 1]) >= cfg.r0 + rk + 2.0 * rr
        for j in range(k):
            gap = np.hypot(cx - obstacles[:, j, None, 0], cy - obstacles[:, j, None, 1])
            ok &= gap >= rk + obstacles[:, j, None, 2] + 2.0 * rr + CLEARANCE
        first = np.argmax(ok, axis=1)
        found = ok[np.arange(batch), first]
        rows = np.flatnonzero(found)
        obstacles[rows, k] = np.stack([cx, cy, rk], axis=-1)[rows, first[rows]]
    return obstacles


def resolve_contacts(bodies: np.ndarray, obstacles: np.ndarray, cfg: HuntingConfig):
    """Slide every body out of the others, the walls and the obstacles (the module's rules).

    Args:
        bodies: ``(B, n + 1, 4)``, the prey last; not changed.
        obstacles: ``(B, K, 3)``.
        cfg: the configuration.

    Returns:
        The corrected bodies, and ``(B, n)`` bool: which pursuers were in contact.
    """
    bodies = bodies.copy()
    n = bodies.shape[1] - 1
    touched = np.zeros(bodies.shape[:1] + (n,), dtype=bool)
    rr = cfg.robot_radius
    if rr > 0.0 and n > 1:
        dx = bodies[:, :n, None, X] - bodies[:, None, :n, X]  # (B, i, j): from j to i
        dy = bodies[:, :n, None, Y] - bodies[:, None, :n, Y]
        gap = np.hypot(dx, dy)
        overlap = (gap < 2.0 * rr) & ~np.eye(n, dtype=bool)
        # on top of each other: pushed apart along x, the lower index to -x
        lower = np.tri(n, k=-1, dtype=bool).T  # i < j
        safe = np.where(gap > 0.0, gap, 1.0)
        ux = np.where(gap > 0.0, dx / safe, np.where(lower, -1.0, 1.0))
        uy = np.where(gap > 0.0, dy / safe, 0.0)
        push = np.where(overlap, 0.5 * (2.0 * rr - gap), 0.0)
        bodies[:, :n, X] += (push * ux).sum(axis=-1)
        bodies[:, :n, Y] += (push * uy).sum(axis=-1)
        touched |= overlap.any(axis=-1)
    if cfg.arena_half_width > 0.0:
        room = cfg.arena_half_width - rr
        for column in (X, Y):
            outside = np.abs(bodies[..., column]) > room
            bodies[..., column] = np.clip(bodies[..., column], -room, room)
            touched |= outside[:, :n]
    for k in range(obstacles.shape[1]):
        cx, cy = obstacles[:, k, None, 0], obstacles[:, k, None, 1]
        reach = obstacles[:, k, None, 2] + rr
        dx, dy = bodies[..., X] - cx, bodies[..., Y] - cy
        gap = np.hypot(dx, dy)
        inside = gap < reach
        safe = np.where(gap > 0.0, gap, 1.0)
        ux = np.where(gap > 0.0, dx / safe, 1.0)  # on the centre: pushed out along +x
        uy = np.where(gap > 0.0, dy / safe, 0.0)
        bodies[..., X] = np.where(inside, cx + ux * reach, bodies[..., X])
        bodies[..., Y] = np.where(inside, cy + uy * reach, bodies[..., Y])
        touched |= inside[:, :n]
    return bodies, touched


def threat_points(bodies: np.ndarray, obstacles: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """``(B, threat_count(cfg, K), 4)`` bodies at the nearest point of every obstacle ``(B, K,
    3)`` (then every wall) to the prey, or on the prey where that point is out of
    ``prey_avoid_range``."""
    prey = bodies[:, -1]
    count = obstacles.shape[1]
    points = np.zeros((bodies.shape[0], threat_count(cfg, count), 4))
    points[..., X] = prey[:, None, X]
    points[..., Y] = prey[:, None, Y]
    if points.shape[1] == 0:
        return points
    reach = cfg.prey_avoid_range
    dx = prey[:, None, X] - obstacles[..., 0]
    dy = prey[:, None, Y] - obstacles[..., 1]
    gap = np.maximum(np.hypot(dx, dy), 1e-12)
    near = gap - obstacles[..., 2] < reach
    radius = obstacles[..., 2]
    points[:, :count, X] = np.where(near, obstacles[..., 0] + dx / gap * radius, prey[:, None, X])
    points[:, :count, Y] = np.where(near, obstacles[..., 1] + dy / gap * radius, prey[:, None, Y])
    if cfg.arena_half_width > 0.0:
        half = cfg.arena_half_width
        for w, (nx, ny) in enumerate(WALL_NORMALS):
            position = prey[:, X] * nx + prey[:, Y] * ny  # along the wall's normal
            near = half - position < reach
            wall = count + w
            if nx:
                points[:, wall, X] = np.where(near, nx * half, prey[:, X])
            else:
                points[:, wall, Y] = np.where(near, ny * half, prey[:, Y])
    return points


# --- scalar forms, for the compiled step (core/compiled_step.py) ----------------------------------


@njit
def resolve_contacts_one(body, n, obstacles, half_width, rr, touched, push):
    """:func:`resolve_contacts` of one episode in place: ``body (n + 1, 4)``, ``obstacles
    (K, 3)``; ``touched (n,)`` is set where a pursuer is in contact; ``push (n, 2)`` is
    scratch space."""
    if rr > 0.0 and n > 1:
        for i in range(n):
            push[i, 0] = 0.0
            push[i, 1] = 0.0
        for i in range(n):
            for j in range(n):
                if i == j:
                    continue
                dx = body[i, X] - body[j, X]
                dy = body[i, Y] - body[j, Y]
                if dx * dx + dy * dy < 4.0 * rr * rr:
                    gap = math.sqrt(dx * dx + dy * dy)
                    if gap > 0.0:
                        ux, uy = dx / gap, dy / gap
                    else:
                        ux, uy = (-1.0 if i < j else 1.0), 0.0
                    amount = 0.5 * (2.0 * rr - gap)
                    push[i, 0] += amount * ux
                    push[i, 1] += amount * uy
                    touched[i] = True
        for i in range(n):
            body[i, X] += push[i, 0]
            body[i, Y] += push[i, 1]
    if half_width > 0.0:
        room = half_width - rr
        for k in range(n + 1):
            for column in (X, Y):
                value = body[k, column]
                if value > room or value < -room:
                    body[k, column] = room if value > room else -room
                    if k < n:
                        touched[k] = True
    for o in range(obstacles.shape[0]):
        cx, cy = obstacles[o, 0], obstacles[o, 1]
        reach = obstacles[o, 2] + rr
        for k in range(n + 1):
            dx, dy = body[k, X] - cx, body[k, Y] - cy
            if dx * dx + dy * dy < reach * reach:
                gap = math.sqrt(dx * dx + dy * dy)
                ux, uy = (dx / gap, dy / gap) if gap > 0.0 else (1.0, 0.0)
                body[k, X] = cx + ux * reach
                body[k, Y] = cy + uy * reach
                if k < n:
                    touched[k] = True


@njit
def threat_points_one(out, body, n, obstacles, half_width, reach):
    """:func:`threat_points` of one episode: writes the pursuers of ``body (n + 1, 4)``, then
    the points, then the prey into ``out (n + m + 1, 4)``, the layout the prey's laws read."""
    m = out.shape[0] - n - 1
    px, py = body[n, X], body[n, Y]
    for i in range(n):
        for c in range(4):
            out[i, c] = body[i, c]
    for c in range(4):
        out[n + m, c] = body[n, c]
    count = obstacles.shape[0]
    for k in range(m):
        row = n + k
        out[row, 0], out[row, 1], out[row, 2], out[row, 3] = px, py, 0.0, 0.0
        if k < count:
            dx, dy = px - obstacles[k, 0], py - obstacles[k, 1]
            radius = obstacles[k, 2]
            if dx * dx + dy * dy < (reach + radius) ** 2:
                gap = max(math.sqrt(dx * dx + dy * dy), 1e-12)
                out[row, X] = obstacles[k, 0] + dx / gap * radius
                out[row, Y] = obstacles[k, 1] + dy / gap * radius
        else:
            w = k - count
            nx, ny = WALL_NORMALS[w]
            if half_width - (px * nx + py * ny) < reach:
                if nx != 0.0:
                    out[row, X] = nx * half_width
                else:
                    out[row, Y] = ny * half_width
