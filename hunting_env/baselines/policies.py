"""Lower references: a random policy and pure pursuit."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hunting_env.baselines.decode import check_observations, decode, prey_speed
from hunting_env.baselines.lyapunov import normalise
from hunting_env.config import HuntingConfig


@dataclass
class RandomPolicy:
    """Uniform normalised actions in ``[-1, 1]^2`` from its own seeded generator."""

    seed: int | None = None
    config: HuntingConfig | None = None
    """The task, whose observation size it then accepts too (with the world's fields)."""
    rng: np.random.Generator = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.rng = np.random.default_rng(self.seed)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = check_observations(obs, self.config)
        return self.rng.uniform(-1.0, 1.0, obs.shape[:-1] + (2,)).astype(np.float32)


@dataclass
class PurePursuitPolicy:
    """Head straight for the prey's position, ignoring the formation.

    Steers with ``omega = -k_heading (theta - beta)`` and drives the speed towards the prey's
    speed plus ``k_speed (r - r0)``, so it closes in and then trails the prey at about ``r0``.
    The prey's speed is rebuilt from the observation (``decode.prey_speed``).
    """

    config: HuntingConfig
    k_heading: float = 2.0
    k_speed: float = 0.5
    k_accel: float = 1.0

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        d = decode(obs, self.config)
        cfg = self.config
        # the physics clips each pursuer's own v_max; the target needs only the team's
        v_max = float(cfg.pursuer_limits[:, 2].max())
        target = np.clip(prey_speed(d) + self.k_speed * d.err_r, cfg.v_min, v_max)
        accel = self.k_accel * (target - d.speed)
        omega = -self.k_heading * d.alpha
        return normalise(np.stack([accel, omega], axis=-1), obs, cfg)
