"""The per-pursuer observation: its named layout, its bounds and its computation.

Each pursuer sees, egocentrically and normalised, everything the cooperative law (eq. 23)
needs: its own formation error, the relative rates, its speed and heading relative to the line
of sight, and the team's summed error (as a mean, with ``1/n`` so the sum can be rebuilt).
Read fields by name, ``obs[..., ERR_R]``, never by number.

====  ==================  ==================================================  =============
idx   name                meaning                                             range
====  ==================  ==================================================  =============
0     ``ERR_R``           ``(r_i - r0) / r0``, distance clipped               [-1, c - 1]
1     ``ERR_BETA``        ``wrap(beta_i - phi_i) / pi``                       [-1, 1]
2     ``ERR_BETA_SIN``    ``sin(beta_i - phi_i)``                             [-1, 1]
3     ``ERR_BETA_COS``    ``cos(beta_i - phi_i)``                             [-1, 1]
4     ``RANGE_RATE``      ``r_i' / s``                                        [-1, 1]
5     ``TANGENTIAL_RATE`` ``r_i beta_i' / s``                                 [-1, 1]
6     ``SPEED``           ``v_i / max(|v_min|, v_max)``                       [-1, 1]
7     ``HEADING_SIN``     ``sin(theta_i - beta_i)``                           [-1, 1]
8     ``HEADING_COS``     ``cos(theta_i - beta_i)``                           [-1, 1]
9     ``TEAM_ERR_R``      ``mean_j (r_j - r0) / r0``, distances clipped       [-1, c - 1]
10    ``TEAM_ERR_BETA``   ``mean_j wrap(beta_j - phi_j) / pi``                [-1, 1]
11    ``INV_TEAM_SIZE``   ``1 / n``                                           [0, 1]
====  ==================  ==================================================  =============

``c`` is ``obs_distance_clip`` and ``s = max(|v_min|, v_max) + v_p`` bounds every relative
speed, so the rates are exact, not clipped.

Version 1 (``obs_version=1``, ``Hunting-v1``) appends seven fields to these twelve, which stay
where they are, so the scripted laws read exactly what they read in version 0:

====  ======================  ==============================================  ==========
idx   name                    meaning                                         range
====  ======================  ==============================================  ==========
12    ``PREY_TURN_RATE``      ``omega_p / omega_p,max`` of the last step      [-1, 1]
13    ``PREY_HEADING_SIN``    ``sin(theta_p - beta_i)``                       [-1, 1]
14    ``PREY_HEADING_COS``    ``cos(theta_p - beta_i)``                       [-1, 1]
15    ``FINE_ERR_R``          ``tanh(e_r / (2 tol_r))``                       [-1, 1]
16    ``FINE_ERR_BETA``       ``tanh(e_beta / (2 tol_beta))``                 [-1, 1]
17    ``CROSS_VELOCITY``      ``v_i sin(theta_i - beta_i) / v_scale``         [-1, 1]
18    ``ALONG_VELOCITY``      ``v_i cos(theta_i - beta_i) / v_scale``         [-1, 1]
====  ======================  ==============================================  ==========

Why: against a prey that steers (eq. 26, random turns) the v0 observation is not Markov, since
the prey's turn rate is hidden while everything else of its motion can be recovered from the
rates, ``v_i`` and ``theta_i - beta_i``. The prey's heading relative to the line of sight makes
the prey's velocity explicit. The fine-scale errors resolve the capture tolerances
(``tol_r = capture_tol_r``, ``tol_beta = capture_tol_beta``), which the coarse errors compress
to a few thousandths, and the two velocity components (``v_scale = max(|v_min|, v_max)``)
spare the network a product of inputs; both measured in ``docs/eval/README.md``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from hunting_env.model.comm import ALL, hears_one
from hunting_env.model.compiled import field_positions, njit, pack
from hunting_env.model.sim import Measurement
from hunting_env.observe.world_observation import (
    world_bounds,
    world_fields,
)

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig

OBS_FIELDS = (
    "ERR_R",
    "ERR_BETA",
    "ERR_BETA_SIN",
    "ERR_BETA_COS",
    "RANGE_RATE",
    "TANGENTIAL_RATE",
    "SPEED",
    "HEADING_SIN",
    "HEADING_COS",
    "TEAM_ERR_R",
    "TEAM_ERR_BETA",
    "INV_TEAM_SIZE",
)
"""Field names in observation order."""
(
    ERR_R,
    ERR_BETA,
    ERR_BETA_SIN,
    ERR_BETA_COS,
    RANGE_RATE,
    TANGENTIAL_RATE,
    SPEED,
    HEADING_SIN,
    HEADING_COS,
    TEAM_ERR_R,
    TEAM_ERR_BETA,
    INV_TEAM_SIZE,
) = range(len(OBS_FIELDS))
OBS_DIM = len(OBS_FIELDS)
"""Size of the version-0 observation (and of the part every version starts with)."""

OBS_FIELDS_V1 = OBS_FIELDS + (
    "PREY_TURN_RATE",
    "PREY_HEADING_SIN",
    "PREY_HEADING_COS",
    "FINE_ERR_R",
    "FINE_ERR_BETA",
    "CROSS_VELOCITY",
    "ALONG_VELOCITY",
)
"""Field names of the version-1 observation, in order."""
(
    PREY_TURN_RATE,
    PREY_HEADING_SIN,
    PREY_HEADING_COS,
    FINE_ERR_R,
    FINE_ERR_BETA,
    CROSS_VELOCITY,
    ALONG_VELOCITY,
) = range(OBS_DIM, len(OBS_FIELDS_V1))
OBS_DIM_V1 = len(OBS_FIELDS_V1)
"""Size of the version-1 observation."""


def obs_fields(cfg: HuntingConfig) -> tuple[str, ...]:
    """The field names of ``cfg``'s observation, in order: the measured ones
    (:func:`measured_fields`), what the pursuer measured at its last ``obs_history`` steps
    (:func:`history_fields`), then its own last actions (``LAST_ACTION_j_ACCEL``,
    ``LAST_ACTION_j_TURN``, ``j = 0`` the latest; none by default, ``obs_last_actions``)."""
    return measured_fields(cfg) + history_fields(cfg) + remembered_action_fields(cfg)


def history_fields(cfg: HuntingConfig) -> tuple[str, ...]:
    """``PAST_j_<FIELD>`` for every measured field, ``j = 1 .. obs_history`` (``1`` the step
    before), step by step: the past observations that follow the measured fields."""
    measured = measured_fields(cfg)
    return tuple(f"PAST_{j}_{name}" for j in range(1, cfg.obs_history + 1) for name in measured)


def measured_fields(cfg: HuntingConfig, every_version: bool = False) -> tuple[str, ...]:
    """The fields of ``cfg``'s observation that are measured (sensing's noise, delay and
    dropout act on them): those of its version, then the world's
    (``hunting_env.observe.world_observation``, none by default). ``every_version``: those of
    every observation version of ``cfg`` (what ``sensing_noise`` may name)."""
    base = OBS_FIELDS_V1 if every_version or cfg.obs_version == 1 else OBS_FIELDS
    return base + world_fields(cfg)


def remembered_action_fields(cfg: HuntingConfig) -> tuple[str, ...]:
    """The names of the remembered actions that follow the measured fields."""
    names: list[str] = []
    for j in range(cfg.obs_last_actions):
        names += [f"LAST_ACTION_{j}_ACCEL", f"LAST_ACTION_{j}_TURN"]
    return tuple(names)


def observed_by(policy, cfg: HuntingConfig) -> HuntingConfig:
    """``cfg`` as ``policy`` observes it: a learned policy's ``observation_settings`` (its
    observation version and remembered actions), or an ``obs_version`` attribute alone;
    other policies take ``cfg`` as it is."""
    settings = getattr(policy, "observation_settings", None)
    if settings is None and hasattr(policy, "obs_version"):
        settings = {"obs_version": policy.obs_version}
    return cfg.replace(**settings) if settings else cfg


def fit_policy(policy, cfg: HuntingConfig):
    """``(task, policy)``: the task ``cfg`` built with the observation ``policy`` was trained
    on (:func:`observed_by`), and the policy fed, by name, the fields it reads.

    A policy with ``observation_fields`` (a learned run records the names of its fields) is
    given exactly those fields of the task's observation, in its own order, whatever else
    the task observes (the world's fields of a run trained without them, say); a field it
    reads that the task lacks is a ``ValueError`` naming it. Other policies play the task
    as they are. This is the one adapter between a task's observation and a policy's.
    """
    task = observed_by(policy, cfg)
    fields = getattr(policy, "observation_fields", None)
    if fields is None:
        return task, policy
    fields, observed = tuple(fields), obs_fields(task)
    if fields == observed:
        return task, policy
    missing = [name for name in fields if name not in observed]
    if missing:
        name = getattr(policy, "name", type(policy).__name__)
        raise ValueError(
            f"{name} reads the observation fields {missing}, which this task does not observe "
            f"(it observes {len(observed)} fields: {', '.join(observed)})"
        )
    return task, FieldSelection(policy, [observed.index(name) for name in fields])


class FieldSelection:
    """``policy`` given the fields ``columns`` of each observation, in that order (see
    :func:`fit_policy`); any other attribute is the policy's own."""

    def __init__(self, policy, columns: list[int]) -> None:
        self.policy = policy
        self.columns = np.asarray(columns, dtype=np.intp)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.policy(np.asarray(obs)[..., self.columns])

    def __getattr__(self, name: str):
        if name in ("policy", "columns"):  # not set yet (copy, pickle): no recursion
            raise AttributeError(name)
        return getattr(self.policy, name)


def obs_dim(cfg: HuntingConfig) -> int:
    """The size of one pursuer's observation under ``cfg``."""
    return len(obs_fields(cfg))


def observation_bounds(cfg: HuntingConfig) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds ``(obs_dim(cfg),)`` float32 of one pursuer's observation."""
    low = -np.ones(obs_dim(cfg), dtype=np.float32)
    high = np.ones(obs_dim(cfg), dtype=np.float32)
    high[ERR_R] = high[TEAM_ERR_R] = cfg.obs_distance_clip - 1.0
    low[INV_TEAM_SIZE] = 0.0
    world_low, world_high = world_bounds(cfg)
    start = len(OBS_FIELDS_V1 if cfg.obs_version == 1 else OBS_FIELDS)
    low[start : start + world_low.size], high[start : start + world_low.size] = (
        world_low,
        world_high,
    )
    measured = len(measured_fields(cfg))
    for j in range(1, cfg.obs_history + 1):  # a past observation has the bounds of the present
        low[j * measured : (j + 1) * measured] = low[:measured]
        high[j * measured : (j + 1) * measured] = high[:measured]
    return low, high  # remembered actions, the last fields, lie in [-1, 1]


def observe(
    meas: Measurement,
    speeds: np.ndarray,
    cfg: HuntingConfig,
    bounds: tuple[np.ndarray, np.ndarray] | None = None,
    heard: np.ndarray | None = None,
) -> np.ndarray:
    """Version-0 observations ``(B, n, OBS_DIM)`` float32 from a measurement and pursuer speeds
    ``(B, n)``; :func:`extend` adds what a later version adds.

    ``bounds`` are :func:`observation_bounds` of ``cfg``, passed by callers that keep them.
    ``heard (B, n, n)`` is ``comm.adjacency``: the team terms sum what each pursuer hears
    (over ``n``); ``None`` hears everyone, and they are the team means.
    """
    rel = meas.rel
    n = cfg.n_pursuers
    obs = np.empty(meas.err_r.shape + (OBS_DIM,), dtype=np.float32)
    err_r = np.minimum(rel.r, cfg.obs_distance_clip * cfg.r0) / cfg.r0 - 1.0
    err_beta = meas.err_beta / np.pi
    obs[..., ERR_R] = err_r
    obs[..., ERR_BETA] = err_beta
    obs[..., ERR_BETA_SIN] = np.sin(meas.err_beta)
    obs[..., ERR_BETA_COS] = np.cos(meas.err_beta)
    scale = 1.0 / cfg.speed_scale
    obs[..., RANGE_RATE] = rel.r_dot * scale
    obs[..., TANGENTIAL_RATE] = rel.tangential * scale
    obs[..., SPEED] = speeds / cfg.pursuer_speed_scale
    obs[..., HEADING_SIN] = np.sin(rel.alpha)
    obs[..., HEADING_COS] = np.cos(rel.alpha)
    if heard is None:
        obs[..., TEAM_ERR_R] = err_r.mean(axis=-1, keepdims=True)
        obs[..., TEAM_ERR_BETA] = err_beta.mean(axis=-1, keepdims=True)
    else:
        obs[..., TEAM_ERR_R] = np.where(heard, err_r[:, None, :], 0.0).sum(axis=-1) / n
        obs[..., TEAM_ERR_BETA] = np.where(heard, err_beta[:, None, :], 0.0).sum(axis=-1) / n
    obs[..., INV_TEAM_SIZE] = 1.0 / n
    # Rounding to float32 can step a value a hair past its bound: keep the space's promise.
    low, high = observation_bounds(cfg) if bounds is None else bounds
    return np.clip(obs, low[:OBS_DIM], high[:OBS_DIM], out=obs)


OBSERVATION_PARAMS = ("r0", "obs_distance_clip", "speed_scale", "pursuer_speed_scale")
"""The ``HuntingConfig`` fields and properties :func:`observe_one` reads, in the order
:func:`observation_params` packs them."""

Q = field_positions("ObservationParam", OBSERVATION_PARAMS)
"""Where each of :data:`OBSERVATION_PARAMS` sits in :func:`observation_params`."""


def observation_params(cfg: HuntingConfig) -> np.ndarray:
    """The configuration's :data:`OBSERVATION_PARAMS`, packed for :func:`observe_one`."""
    return pack(cfg, OBSERVATION_PARAMS)


@njit
def observe_one(out, rel, trig, err_beta, speeds, n, q, low, high, graph, radius, body):
    """:func:`observe` for one episode, written into ``out (n, OBS_DIM)``.

    ``rel (6, n)`` holds ``r, beta, r_dot, tangential, beta_dot, alpha``; ``trig (2, n)`` the
    cosine and sine of ``alpha``; ``err_beta (n,)`` the bearing errors; ``speeds (n,)`` the
    pursuers' speeds; ``q`` is :func:`observation_params`; ``low``, ``high`` are
    :func:`observation_bounds`; ``graph`` and ``radius`` the communication graph's code and
    radius (``comm``), over the bodies ``body (n + 1, 4)``.
    """
    r0, distance_clip = q[Q.r0], q[Q.obs_distance_clip]
    speed_scale, pursuer_speed_scale = q[Q.speed_scale], q[Q.pursuer_speed_scale]
    err_r_sum = 0.0
    err_beta_sum = 0.0
    for i in range(n):
        e_r = min(rel[0, i], distance_clip * r0) / r0 - 1.0
        e_b = err_beta[i] / math.pi
        err_r_sum += e_r
        err_beta_sum += e_b
        out[i, ERR_R] = e_r
        out[i, ERR_BETA] = e_b
        out[i, ERR_BETA_SIN] = math.sin(err_beta[i])
        out[i, ERR_BETA_COS] = math.cos(err_beta[i])
        out[i, RANGE_RATE] = rel[2, i] / speed_scale
        out[i, TANGENTIAL_RATE] = rel[3, i] / speed_scale
        out[i, SPEED] = speeds[i] / pursuer_speed_scale
        out[i, HEADING_SIN] = trig[1, i]
        out[i, HEADING_COS] = trig[0, i]
    for i in range(n):
        if graph == ALL:
            out[i, TEAM_ERR_R] = err_r_sum / n
            out[i, TEAM_ERR_BETA] = err_beta_sum / n
        else:
            heard_r = 0.0
            heard_beta = 0.0
            for j in range(n):
                if hears_one(i, j, n, graph, radius, body):
                    heard_r += min(rel[0, j], distance_clip * r0) / r0 - 1.0
                    heard_beta += err_beta[j] / math.pi
            out[i, TEAM_ERR_R] = heard_r / n
            out[i, TEAM_ERR_BETA] = heard_beta / n
        out[i, INV_TEAM_SIZE] = 1.0 / n
        for f in range(OBS_DIM):
            out[i, f] = min(max(out[i, f], low[f]), high[f])
