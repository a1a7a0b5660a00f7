"""The prey agent's observation: its named layout, its bounds and its computation.

With ``prey_mode="agent"`` the prey (``prey_0``) sees every pursuer egocentrically, in its own
frame, and the pursuers are listed nearest first, so that the layout does not depend on how the
pursuers are numbered. Read fields by name, ``obs[..., TURN_RATE]`` for the prey's own and
``pursuer_blocks(obs)[..., k, DISTANCE]`` for its ``k``-th nearest pursuer, never by number.

====  ==================  ==================================================  ==========
idx   name                meaning                                             range
====  ==================  ==================================================  ==========
0     ``TURN_RATE``       the prey's ``omega_p / omega_p,max`` of the last    [-1, 1]
                          step
1     ``INV_TEAM_SIZE``   ``1 / n``                                           [0, 1]
====  ==================  ==================================================  ==========

Then, for the ``k``-th nearest pursuer (``k = 0 .. n-1``), a block of seven at
``2 + 7 k``:

====  ==================  ==================================================  ==========
+     name                meaning                                             range
====  ==================  ==================================================  ==========
0     ``DISTANCE``        ``r_i / (r_i + r0)``                                [0, 1]
1     ``BEARING_SIN``     ``sin(b_i - theta_p)``, ``b_i`` the direction from  [-1, 1]
                          the prey to the pursuer (``beta_i + pi``)
2     ``BEARING_COS``     ``cos(b_i - theta_p)``                              [-1, 1]
3     ``RANGE_RATE``      ``r_i' / s``                                        [-1, 1]
4     ``HEADING_SIN``     ``sin(theta_i - theta_p)``                          [-1, 1]
5     ``HEADING_COS``     ``cos(theta_i - theta_p)``                          [-1, 1]
6     ``SPEED``           ``(v_i - v_p) / s``                                 [-1, 1]
====  ==================  ==================================================  ==========

Where the prey controls its speed (``prey_action="turn_and_speed"``), one field follows the
blocks:

==========================  ================================================  ==========
name                        meaning                                           range
==========================  ================================================  ==========
``OWN_SPEED``               ``v_p / v_p,max`` (``HuntingConfig.prey_top_speed``)  [0, 1]
==========================  ================================================  ==========

In a world the prey avoids (obstacles or an arena, with ``prey_avoid_range > 0``), three
fields come last: the sum ``w = sum_q (p - q) / |p - q|^2`` over the nearest point
``q`` of every obstacle and wall within ``prey_avoid_range`` (``world.threat_points``), which
eq. 26 adds to the pursuers' sum (docs/model.md, "The world"):

==========================  ================================================  ==========
name                        meaning                                           range
==========================  ================================================  ==========
``WORLD_THREAT``            ``r0 |w| / (1 + r0 |w|)``                         [0, 1]
``WORLD_THREAT_SIN``        ``sin(angle(w) - theta_p)`` (``0`` when ``w = 0``)  [-1, 1]
``WORLD_THREAT_COS``        ``cos(angle(w) - theta_p)`` (``1`` when ``w = 0``)  [-1, 1]
==========================  ================================================  ==========

``s = max(|v_min|, v_max) + v_p,max`` bounds every relative speed, as in the pursuers'
observation. The distance is ``r / (r + r0)`` rather than clipped: it is bounded, it keeps far
pursuers apart, and it can be inverted (``r = r0 f / (1 - f)``), so that eq. 26, which weights
each pursuer by ``1 / r_i``, can act through this observation (``baselines.prey_policies``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from hunting_env.model.dynamics import THETA, V, X, Y
from hunting_env.model.relative import R_EPS, Relative
from hunting_env.model.world import threat_count, threat_points
from hunting_env.observe.prey_team_summary import TEAM_FIELDS, TEAM_LOW, team_summary

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig

PREY_OWN_FIELDS = ("TURN_RATE", "INV_TEAM_SIZE")
"""The prey's own fields, first in its observation."""
TURN_RATE, INV_TEAM_SIZE = range(len(PREY_OWN_FIELDS))
PURSUER_FIELDS = (
    "DISTANCE",
    "BEARING_SIN",
    "BEARING_COS",
    "RANGE_RATE",
    "HEADING_SIN",
    "HEADING_COS",
    "SPEED",
)
"""The fields of each pursuer's block, in block order."""
(DISTANCE, BEARING_SIN, BEARING_COS, RANGE_RATE, HEADING_SIN, HEADING_COS, SPEED) = range(
    len(PURSUER_FIELDS)
)
OWN_DIM = len(PREY_OWN_FIELDS)
BLOCK_DIM = len(PURSUER_FIELDS)
PREY_SPEED_FIELDS = ("OWN_SPEED",)
"""The field after the blocks where the prey controls its speed
(``prey_action="turn_and_speed"``): ``v_p / prey_top_speed``."""
ABSENT_BLOCK = np.array([1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0], dtype=np.float32)
"""A block with no pursuer behind it (version 1, fewer pursuers than ``prey_obs_nearest``): as
far away as can be (``DISTANCE`` 1), straight ahead, at rest relative to the prey."""
WORLD_THREAT_FIELDS = ("WORLD_THREAT", "WORLD_THREAT_SIN", "WORLD_THREAT_COS")
"""The fields after the blocks where the prey avoids a world (:func:`prey_observes_world`)."""


def prey_observes_world(cfg: HuntingConfig) -> bool:
    """Whether the prey's observation has :data:`WORLD_THREAT_FIELDS`: it avoids obstacles or
    walls (eq. 26 counts them)."""
    return threat_count(cfg, cfg.obstacle_count) > 0


def prey_obs_dim(
    n_pursuers: int, world: bool = False, speed: bool = False, version: int = 0, nearest: int = 3
) -> int:
    """The size of the prey's observation with ``n_pursuers`` pursuers (and, ``speed``, its own
    speed; ``world``, the world's threat fields; ``version`` 1, the ``nearest`` nearest
    pursuers and the team summary)."""
    return len(prey_obs_fields(n_pursuers, world, speed, version, nearest))


def prey_obs_fields(
    n_pursuers: int, world: bool = False, speed: bool = False, version: int = 0, nearest: int = 3
) -> tuple[str, ...]:
    """The names of the prey's observation, in order (``nearest_k.FIELD`` for the blocks)."""
    shown = n_pursuers if version == 0 else nearest
    blocks = (f"nearest_{k}.{name}" for k in range(shown) for name in PURSUER_FIELDS)
    team = TEAM_FIELDS if version == 1 else ()
    own_speed = PREY_SPEED_FIELDS if speed else ()
    world_fields = WORLD_THREAT_FIELDS if world else ()
    return (*PREY_OWN_FIELDS, *blocks, *team, *own_speed, *world_fields)


def prey_layout(cfg: HuntingConfig) -> dict[str, Any]:
    """The arguments of :func:`prey_obs_dim` and :func:`prey_obs_fields` for ``cfg``."""
    return {
        "n_pursuers": cfg.n_pursuers,
        "world": prey_observes_world(cfg),
        "speed": cfg.prey_controls_speed,
        "version": cfg.prey_obs_version,
        "nearest": cfg.prey_obs_nearest,
    }


def blocks_end(layout: dict[str, Any]) -> int:
    """Where the pursuers' blocks of a :func:`prey_layout` end (the team summary, the own
    speed or the world's fields follow)."""
    shown = layout["n_pursuers"] if layout["version"] == 0 else layout["nearest"]
    return OWN_DIM + BLOCK_DIM * shown


PREY_SETTINGS = ("prey_obs_version", "prey_obs_nearest", "prey_action")
"""The ``HuntingConfig`` fields that shape a prey policy's observation and action: the tasks a
learned prey plays are built with those it trained with."""


def prey_observed_by(prey_policy, cfg: HuntingConfig) -> HuntingConfig:
    """``cfg`` as ``prey_policy`` observes and acts: a learned prey's ``prey_settings``
    (:data:`PREY_SETTINGS` of its run); other policies take ``cfg`` as it is."""
    settings = getattr(prey_policy, "prey_settings", None)
    return cfg.replace(**settings) if settings else cfg


def world_threat(bodies: np.ndarray, obstacles: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """``w = sum_q (p - q) / |p - q|^2`` ``(B, 2)`` over the prey's threat points of the world
    (``world.threat_points``; a point out of range sits on the prey and adds 0), floored as
    eq. 26's pursuers are (``prey.threat_direction``)."""
    points = threat_points(bodies, obstacles, cfg)
    dx = bodies[:, -1, None, X] - points[..., X]
    dy = bodies[:, -1, None, Y] - points[..., Y]
    weight = 1.0 / np.maximum(dx * dx + dy * dy, R_EPS * R_EPS)
    return np.stack([(dx * weight).sum(axis=-1), (dy * weight).sum(axis=-1)], axis=-1)


def world_threat_vector(obs: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """``w`` in the prey's frame ``(B, 2)``, rebuilt from observations with
    :data:`WORLD_THREAT_FIELDS` (``|w| = f / ((1 - f) r0)``)."""
    f, sin, cos = (obs[..., -3 + k] for k in range(3))
    size = f / (np.maximum(1.0 - f, 1e-12) * cfg.r0)
    return np.stack([size * cos, size * sin], axis=-1)


def pursuer_blocks(obs: np.ndarray) -> np.ndarray:
    """The pursuers' blocks of prey observations ``(..., prey_obs_dim(n))`` as a view
    ``(..., n, BLOCK_DIM)``, nearest first."""
    return obs[..., OWN_DIM:].reshape(*obs.shape[:-1], -1, BLOCK_DIM)


def prey_observation_bounds(cfg: HuntingConfig) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds ``(prey_obs_dim(**prey_layout(cfg)),)`` float32 of the prey's
    observation."""
    layout = prey_layout(cfg)
    low = -np.ones(prey_obs_dim(**layout), dtype=np.float32)
    high = np.ones_like(low)
    low[INV_TEAM_SIZE] = 0.0
    end = blocks_end(layout)
    pursuer_blocks(low[:end])[:, DISTANCE] = 0.0
    if layout["version"] == 1:
        low[end : end + len(TEAM_FIELDS)] = TEAM_LOW
        end += len(TEAM_FIELDS)
    if layout["speed"]:
        low[end] = 0.0
    if layout["world"]:
        low[-3] = 0.0
    return low, high


def observe_prey(
    bodies: np.ndarray,
    prey_turn_rate: np.ndarray,
    rel: Relative,
    cfg: HuntingConfig,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    obstacles: np.ndarray | None = None,
) -> np.ndarray:
    """The prey's observations ``(B, prey_obs_dim(**prey_layout(cfg)))`` float32.

    Args:
        bodies: ``(B, n + 1, 4)``, the pursuers then the prey (``sim.HuntingState.bodies``).
        prey_turn_rate: the prey's ``omega_p`` over the last step ``(B,)``.
        rel: the relative kinematics of the same state (``sim.Measurement.rel``).
        cfg: the configuration.
        bounds: :func:`prey_observation_bounds` of ``cfg``, passed by callers that keep them.
        obstacles: ``(B, K, 3)`` (``sim.HuntingState.obstacles``), where the prey observes the
            world (:func:`prey_observes_world`).
    """
    batch, n = rel.r.shape
    theta_p = bodies[:, n, THETA, None]
    order = np.argsort(rel.r, axis=-1, kind="stable")  # nearest first; ties by index

    def nearest_first(values: np.ndarray) -> np.ndarray:
        return np.take_along_axis(values, order, axis=-1)

    r = nearest_first(rel.r)
    bearing = nearest_first(rel.beta) + np.pi - theta_p
    heading = nearest_first(bodies[:, :n, THETA]) - theta_p
    scale = 1.0 / cfg.speed_scale
    layout = prey_layout(cfg)
    obs = np.empty((batch, prey_obs_dim(**layout)), dtype=np.float32)
    turn = prey_turn_rate / cfg.prey_omega_max if cfg.prey_omega_max > 0 else 0.0 * prey_turn_rate
    obs[:, TURN_RATE] = turn
    obs[:, INV_TEAM_SIZE] = 1.0 / n
    end = blocks_end(layout)
    blocks = pursuer_blocks(obs[:, :end])
    shown = min(n, blocks.shape[1])  # version 1 with fewer pursuers than blocks: padded
    blocks[:, shown:] = ABSENT_BLOCK
    blocks[:, :shown, DISTANCE] = (r / (r + cfg.r0))[:, :shown]
    blocks[:, :shown, BEARING_SIN] = np.sin(bearing)[:, :shown]
    blocks[:, :shown, BEARING_COS] = np.cos(bearing)[:, :shown]
    blocks[:, :shown, RANGE_RATE] = (nearest_first(rel.r_dot) * scale)[:, :shown]
    blocks[:, :shown, HEADING_SIN] = np.sin(heading)[:, :shown]
    blocks[:, :shown, HEADING_COS] = np.cos(heading)[:, :shown]
    speeds = (nearest_first(bodies[:, :n, V]) - bodies[:, n, V, None]) * scale
    blocks[:, :shown, SPEED] = speeds[:, :shown]
    if layout["version"] == 1:
        obs[:, end : end + len(TEAM_FIELDS)] = team_summary(bodies, rel.r, cfg.r0)
        end += len(TEAM_FIELDS)
    if layout["speed"]:
        obs[:, end] = bodies[:, n, V] / max(cfg.prey_top_speed, 1e-12)
    if layout["world"]:
        w = world_threat(bodies, obstacles, cfg)
        size = cfg.r0 * np.hypot(w[:, 0], w[:, 1])
        angle = np.arctan2(w[:, 1], w[:, 0]) - theta_p[:, 0]
        obs[:, -3] = size / (1.0 + size)
        obs[:, -2] = np.where(size > 0.0, np.sin(angle), 0.0)
        obs[:, -1] = np.where(size > 0.0, np.cos(angle), 1.0)
    # Rounding to float32 can step a value a hair past its bound: keep the space's promise.
    low, high = prey_observation_bounds(cfg) if bounds is None else bounds
    return np.clip(obs, low, high, out=obs)


__all__ = [
    "ABSENT_BLOCK",
    "PREY_OWN_FIELDS",
    "PREY_SETTINGS",
    "PREY_SPEED_FIELDS",
    "PURSUER_FIELDS",
    "WORLD_THREAT_FIELDS",
    "prey_observes_world",
    "world_threat",
    "world_threat_vector",
    "observe_prey",
    "prey_obs_dim",
    "prey_obs_fields",
    "blocks_end",
    "prey_layout",
    "prey_observed_by",
    "prey_observation_bounds",
    "pursuer_blocks",
]
