"""The cooperative law with a collision-avoidance layer: ``--policy safe_cooperative``.

The paper's law (eq. 23, :class:`~hunting_env.baselines.lyapunov.LyapunovPolicy`) stays
exactly the paper's; this policy computes it and then filters its controls against what the
pursuer observes of the world (the obstacle and wall fields of
``hunting_env.observe.world_observation``). For each observed obstacle or wall at surface distance
``s``, bearing ``b`` from the heading, with the pursuer at speed ``v``:

- **speed** (a discrete-time control barrier function): with ``h = s - robot_radius -
  margin``, the speed towards it after the step must satisfy ``v' cos b <= gamma max(h, 0)``.
  Where ``cos b > 0`` this caps the acceleration at ``(gamma max(h, 0) / cos b - v) / dt``;
  the smallest cap over all observed surfaces wins when it is below the law's acceleration.
- **heading** (a potential field): within ``influence`` metres of a surface ahead
  (``cos b > 0``), the turn rate is blended towards a full turn away from it,
  ``omega <- (1 - w) omega - w sign(b) omega_max`` with ``w = turn_gain (1 - h / influence)``
  clipped to ``[0, 1]`` (to the left when it is dead ahead). A sum of repulsions
  would leave a pursuer facing a surface stuck where the law's turn cancels it; the blend
  gives the turn away the last word at contact.

The law's controls are saturated to the limits before the layer acts. With no obstacle or wall
in sensing range the layer changes nothing, and the policy acts as the cooperative law. It
cannot see other pursuers, so it does not prevent pursuer-pursuer contacts.
The model: docs/model.md, "The world".
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hunting_env.baselines.decode import action_limits, check_observations
from hunting_env.baselines.lyapunov import LyapunovGains, LyapunovPolicy, normalise
from hunting_env.config import HuntingConfig
from hunting_env.observe.observation import SPEED, obs_fields


@dataclass
class SafetyLayer:
    """The safety layer's parameters."""

    margin: float = 1.0
    """Distance (m) beyond the robot's radius that the barrier keeps free."""
    gamma: float = 1.0
    """Barrier rate (1/s): the speed towards a surface is at most ``gamma`` times the room."""
    influence: float = 8.0
    """Distance (m) within which a surface ahead turns the pursuer away."""
    turn_gain: float = 1.0
    """How strongly a surface ahead takes over the turn rate (1: fully, at contact)."""

    def __post_init__(self) -> None:
        for name in ("margin", "gamma", "influence", "turn_gain"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0) or (name == "influence" and value == 0):
                raise ValueError(f"SafetyLayer.{name}={value!r} is invalid; allowed: >= 0")


def surface_fields(cfg: HuntingConfig) -> list[tuple[int, int, int]]:
    """The positions ``(distance, sin, cos)`` of every observed obstacle and wall."""
    names = obs_fields(cfg)
    prefixes = [f"OBSTACLE_{k}" for k in range(cfg.obs_obstacles)]
    prefixes += ["WALL"] if cfg.arena_half_width > 0.0 else []
    return [
        tuple(names.index(f"{p}_{part}") for part in ("DISTANCE", "SIN", "COS")) for p in prefixes
    ]


@dataclass
class SafeCooperativePolicy:
    """Eq. 23 followed by the safety layer (the module's rules), from observations."""

    config: HuntingConfig
    gains: LyapunovGains = field(default_factory=LyapunovGains)
    safety: SafetyLayer = field(default_factory=SafetyLayer)

    def __post_init__(self) -> None:
        self._law = LyapunovPolicy(self.config, self.gains, cooperative=True)
        self._surfaces = surface_fields(self.config)

    def controls(self, obs: np.ndarray) -> np.ndarray:
        """The filtered ``(a, omega)`` ``(..., 2)`` in SI units."""
        cfg, layer = self.config, self.safety
        u = self._law.controls(obs)
        if not self._surfaces:
            return u
        obs = check_observations(obs, cfg)
        limits = action_limits(obs, cfg)
        a_max, omega_max = limits[..., 0], limits[..., 1]
        speed = cfg.pursuer_speed_scale * obs[..., SPEED]
        # the law's controls within the limits first: unsaturated, its turn rate (tens of
        # rad/s near a singular B_i) would drown the turn away
        accel = np.clip(u[..., 0], -a_max, a_max)
        omega = np.clip(u[..., 1], -omega_max, omega_max)
        for distance, sin, cos in self._surfaces:
            seen = obs[..., distance] < 1.0
            room = obs[..., distance] * cfg.obstacle_sensing_range - cfg.robot_radius - layer.margin
            bearing_cos, bearing_sin = obs[..., cos], obs[..., sin]
            ahead = seen & (bearing_cos > 1e-3)
            cap = layer.gamma * np.maximum(room, 0.0) / np.where(ahead, bearing_cos, 1.0)
            accel = np.where(ahead, np.minimum(accel, (cap - speed) / cfg.dt), accel)
            # blend the law's turn with a full turn away, the more the closer
            closeness = np.clip(1.0 - room / layer.influence, 0.0, 1.0)
            weight = np.where(ahead, np.clip(layer.turn_gain * closeness, 0.0, 1.0), 0.0)
            side = np.where(bearing_sin > 0.0, 1.0, -1.0)  # dead ahead: turn left
            omega = (1.0 - weight) * omega - weight * side * omega_max
        return np.stack([accel, omega], axis=-1)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        """Normalised actions ``(..., 2)`` float32, saturated to ``[-1, 1]``."""
        return normalise(self.controls(obs), obs, self.config)
