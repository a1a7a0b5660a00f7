"""The paper's Lyapunov controllers as policies from observations to normalised actions.

* :class:`IndividualLyapunovPolicy`, eq. 19: ``u_i = B_i^{-1}(-f_i - l1 e_i1 - l2 e_i2)``.
* :class:`CooperativeLyapunovPolicy`, eq. 23:
  ``u_i = B_i^{-1}(-f_i - l1 e_i1 - l2 e_i2 - l3 sum_j e_j1)``.

``f_i`` and ``B_i`` are ``hunting_env.model.relative``'s (eqs. 12–13), the same functions the
simulator's model is written with. With ``e_i2 = (r', beta')`` the closed loop is
``e'' = -l1 e - l2 e' (- l3 sum_j e_j)``, linear and Hurwitz for positive gains, while no limit
saturates and the prey does not manoeuvre.

Regularisation: ``B_i`` is singular at ``v_i = 0`` (``det B_i = v_i / r_i``), where the paper's
pursuers start. The inverse is taken with ``v`` replaced by ``sign(v) max(|v|, v_eps)``
(``sign(0) = +1``), which leaves the acceleration row exact and bounds the turn rate; the
result is then saturated to the action limits ``|a| <= a_max``, ``|omega| <= omega_max``.

The model: docs/model.md, "Errors and the laws".
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hunting_env.baselines.decode import (
    Decoded,
    action_limits,
    check_observations,
    decode,
    prey_speed,
)
from hunting_env.config import HuntingConfig
from hunting_env.model.relative import (
    R_EPS,
    dynamics_terms,
    input_matrix_inverse,
    prey_manoeuvre_terms,
)
from hunting_env.observe.observation import OBS_FIELDS_V1

PAPER_LAMBDA1 = (0.1, 0.13)
PAPER_LAMBDA2 = (0.5, 1.0)
PAPER_LAMBDA3 = (0.003, 0.001)
"""The paper's gains (section IV), the diagonals of ``lambda_1, lambda_2, lambda_3``."""


@dataclass
class LyapunovGains:
    """Diagonal gains ``(distance, line of sight)`` of eqs. 19 and 23 and the regularisation."""

    lambda1: tuple[float, float] = PAPER_LAMBDA1
    lambda2: tuple[float, float] = PAPER_LAMBDA2
    lambda3: tuple[float, float] = PAPER_LAMBDA3
    v_eps: float = 0.5
    """Speeds closer to 0 than this (m/s) count as ``+-v_eps`` when inverting ``B_i``."""

    def __post_init__(self) -> None:
        for name in ("lambda1", "lambda2", "lambda3"):
            value = tuple(float(g) for g in getattr(self, name))
            if len(value) != 2 or not all(np.isfinite(value)) or min(value) < 0.0:
                raise ValueError(
                    f"LyapunovGains.{name}={getattr(self, name)!r} is invalid; "
                    "allowed: two finite, non-negative numbers"
                )
            setattr(self, name, value)
        if not (np.isfinite(self.v_eps) and self.v_eps > 0.0):
            raise ValueError(f"LyapunovGains.v_eps={self.v_eps!r} is invalid; allowed: > 0")


def regularised_speed(speed: np.ndarray, v_eps: float) -> np.ndarray:
    """``sign(v) max(|v|, v_eps)`` with ``sign(0) = +1``: keeps ``B_i`` invertible."""
    return np.where(speed < 0.0, -1.0, 1.0) * np.maximum(np.abs(speed), v_eps)


@dataclass
class LyapunovPolicy:
    """Eq. 23 (``cooperative=True``) or eq. 19 (``cooperative=False``) from observations.

    Args:
        config: the task (for its scales and action limits).
        gains: the gains; the paper's by default.
        cooperative: add the cooperative term ``-lambda3 sum_j e_j1``.
        coupling: ``"sum"`` for eq. 23; ``"consensus"`` for the paper's first form, read as
            ``-(l1 - l3) e_i1 - l3 sum_j (e_i1 - e_j1)`` (not algebraically equal to eq. 23;
            see docs/model.md, "Errors and the laws").
    """

    config: HuntingConfig
    gains: LyapunovGains = field(default_factory=LyapunovGains)
    cooperative: bool = True
    coupling: str = "sum"

    def __post_init__(self) -> None:
        if self.coupling not in ("sum", "consensus"):
            raise ValueError(f"coupling={self.coupling!r} is invalid; allowed: 'sum', 'consensus'")

    def controls(self, obs: np.ndarray) -> np.ndarray:
        """Unsaturated ``(a, omega)`` ``(..., 2)`` in SI units for observations ``(..., d)``
        of either version."""
        d = decode(obs, self.config)
        g = self.gains
        l1, l2, l3 = (np.asarray(x) for x in (g.lambda1, g.lambda2, g.lambda3))
        r = np.maximum(d.r, R_EPS)
        beta_dot = d.tangential / r
        e1 = np.stack([d.err_r, d.err_beta], axis=-1)
        e2 = np.stack([d.r_dot, beta_dot], axis=-1)
        team = np.stack([d.team_sum_r, d.team_sum_beta], axis=-1)
        if not self.cooperative:
            desired = -l1 * e1 - l2 * e2  # eq. 19
        elif self.coupling == "sum":
            desired = -l1 * e1 - l2 * e2 - l3 * team  # eq. 23
        else:
            n = d.team_size[..., None]
            desired = -(l1 - l3) * e1 - l2 * e2 - l3 * (n * e1 - team)
        speed = regularised_speed(d.speed, g.v_eps)
        f, _ = dynamics_terms(r, d.r_dot, beta_dot, speed, d.alpha)
        b_inv = input_matrix_inverse(r, speed, d.alpha)
        return np.einsum("...ij,...j->...i", b_inv, desired - f - self.prey_terms(obs, d))

    def prey_terms(self, obs: np.ndarray, d: Decoded) -> np.ndarray | float:
        """What the law cancels of the prey's manoeuvre: nothing, as in the paper (eq. 14
        assumes a prey that does not manoeuvre)."""
        return 0.0

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Normalised actions ``(..., 2)`` float32, saturated to ``[-1, 1]``."""
        return normalise(self.controls(obs), obs, self.config)


TRACKING_GAINS = LyapunovGains(lambda1=(2.0, 2.0), lambda2=(3.0, 3.0))
"""Gains for :class:`FeedforwardLyapunovPolicy`: the closed loop ``e'' + 3 e' + 2 e = 0`` has
the real poles ``-1`` and ``-2`` (errors fall by ``e`` in about a second, without overshoot)
where the paper's are ``-0.25 +- 0.19i`` and ``-0.15, -0.85``; ``lambda3`` is the paper's."""


@dataclass
class FeedforwardLyapunovPolicy(LyapunovPolicy):
    """Eq. 23 for a prey that turns: ``u_i = B_i^{-1}(-f_i - g_i - l1 e_i1 - l2 e_i2 - l3
    sum_j e_j1)``, where ``g_i`` (``relative.prey_manoeuvre_terms``) is what the prey's turn
    of the last step adds to the relative dynamics.

    It reads observation version 1 (``PREY_TURN_RATE``, ``PREY_HEADING_*``) and plays every
    task with it (``obs_version = 1``, which ``observation.fit_policy`` follows). The prey's
    acceleration is not observed and is not fed forward: against a prey that changes its speed
    the closed loop is linear only between the changes. The model: docs/model.md, "Errors and
    the laws".
    """

    gains: LyapunovGains = field(default_factory=lambda: TRACKING_GAINS)
    obs_version: int = field(default=1, init=False)
    """The observation it reads (``observation.observed_by``)."""

    def __post_init__(self) -> None:
        super().__post_init__()
        self.config = self.config.replace(obs_version=1)
        self._turn_rate, self._heading_sin, self._heading_cos = (
            OBS_FIELDS_V1.index(name)
            for name in ("PREY_TURN_RATE", "PREY_HEADING_SIN", "PREY_HEADING_COS")
        )

    def prey_terms(self, obs: np.ndarray, d: Decoded) -> np.ndarray:
        """``g_i`` of the prey's last turn rate at its observed heading and rebuilt speed."""
        obs = np.asarray(obs, dtype=np.float64)
        if obs.shape[-1] < len(OBS_FIELDS_V1):
            raise ValueError(
                f"observations have shape {obs.shape}; cooperative_feedforward reads "
                f"observation version 1 ({len(OBS_FIELDS_V1)} fields, PREY_TURN_RATE and "
                "PREY_HEADING_* among them): build the task with obs_version=1 "
                "(observation.fit_policy does)"
            )
        prey_alpha = np.arctan2(obs[..., self._heading_sin], obs[..., self._heading_cos])
        turn_rate = self.config.prey_omega_max * obs[..., self._turn_rate]
        return prey_manoeuvre_terms(d.r, prey_speed(d), prey_alpha, 0.0, turn_rate)


def normalise(controls: np.ndarray, obs: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """``(a, omega)`` ``(..., 2)`` in SI units as normalised actions, saturated to ``[-1, 1]``:
    over the team's limits, or in a mixed team each pursuer's own, read from its observation
    ``obs (..., d)`` (``decode.action_limits``)."""
    if cfg.is_mixed_team:
        limits = action_limits(check_observations(obs, cfg), cfg)
    else:
        limits = np.array([cfg.a_max, cfg.omega_max])
    return np.clip(controls / limits, -1.0, 1.0).astype(np.float32)


def CooperativeLyapunovPolicy(config: HuntingConfig, **kwargs) -> LyapunovPolicy:  # noqa: N802
    """The cooperative law, eq. 23 (the paper's controller)."""
    return LyapunovPolicy(config, cooperative=True, **kwargs)


def IndividualLyapunovPolicy(config: HuntingConfig, **kwargs) -> LyapunovPolicy:  # noqa: N802
    """The individual law, eq. 19."""
    return LyapunovPolicy(config, cooperative=False, **kwargs)
