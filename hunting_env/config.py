"""The one frozen, validated configuration of a hunting task, and the named scenarios.

Every parameter of the simulator, the observation, the reward and the episode lives in
:class:`HuntingConfig`. It is checked once, in ``__post_init__``; an invalid value raises a
``ValueError`` that names the field, the value and what is allowed. Derived quantities are
properties, never stored copies.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hunting_env.prey import PREY_MODES
from hunting_env.scenarios import PAPER_SETUP, PAPER_UNBOUNDED, SCENARIOS

# Limits beyond which the simulation overflows or cannot count its steps: the shortest control
# period (s), the largest speed (m/s), rate bound or gain, distance (m or multiples of r0) and
# capture hold time (s).
MIN_DT, MAX_SPEED, MAX_RATE, MAX_DISTANCE, MAX_HOLD_TIME = 1e-6, 1e4, 1e6, 1e6, 1e9

SLOT_ASSIGNMENTS = ("fixed", "nearest")
START_MODES = ("random", "fixed")
REWARD_SHARING = ("individual", "team")
OBS_VERSIONS = (0, 1)
"""Observation layouts: ``0`` for ``Hunting-v0``, ``1`` for ``Hunting-v1``."""


@dataclass(frozen=True)
class HuntingConfig:
    """All parameters of a cooperative hunting task (the model: docs/model.md).

    Lengths are in metres, times in seconds, angles in radians.
    """

    # --- team and timing -------------------------------------------------------------------
    n_pursuers: int = 3
    """Number of pursuers ``n`` (2 to 32)."""
    dt: float = 0.1
    """Control period: each action is held for ``dt`` seconds."""
    substeps: int = 1
    """Integration substeps per control period (RK4 each); prey steering is updated per substep."""
    max_cycles: int = 500
    """Steps before the episode is truncated."""

    # --- pursuer limits (ours: the paper has none) -----------------------------------------
    a_max: float = 10.0
    """Acceleration bound ``|a| <= a_max`` (m/s^2); an action of +-1 maps to +-a_max."""
    omega_max: float = 3.0
    """Turn-rate bound ``|omega| <= omega_max`` (rad/s); an action of +-1 maps to +-omega_max."""
    v_min: float = 0.0
    """Lowest pursuer speed (m/s); negative values allow reversing."""
    v_max: float = 20.0
    """Highest pursuer speed (m/s)."""

    # --- desired encirclement (eq. 1) -------------------------------------------------------
    r0: float = 10.0
    """Radius of the desired circle around the prey."""
    slot_assignment: str = "nearest"
    """``fixed``: pursuer ``i`` takes slot ``i``; ``nearest``: the assignment, made at reset,
    that minimises the total angular travel."""
    slot_offset: float = 0.0
    """``phi_0``: the bearing of slot 0; slot ``k`` is at ``phi_0 + 2 pi k / n``."""

    # --- the prey --------------------------------------------------------------------------
    prey_mode: str = "reactive"
    """One of :data:`PREY_MODES`."""
    prey_speed: float = 10.0
    """The prey's constant speed ``v_p``."""
    prey_k_omega: float = 1.0
    """Steering gain ``K_omega`` of the reactive escape (eq. 26), in 1/s."""
    prey_omega_max: float = 1.0
    """Bound on the prey's turn rate ``|omega_p|`` from every behaviour combined."""
    prey_turn_rate: float = 0.5
    """Largest random turn rate of the ``random`` and ``reactive_noisy`` behaviours (rad/s)."""
    prey_turn_switch_rate: float = 0.5
    """Mean number of random-turn changes per second (a Poisson process)."""

    # --- starting state --------------------------------------------------------------------
    start: str = "random"
    """``random``: pursuers at random bearings and distances, random headings, speed 0;
    ``fixed``: the positions given in ``initial_pursuers`` and ``initial_prey``."""
    start_distance_min: float = 20.0
    """Closest random start distance of a pursuer from the prey."""
    start_distance_max: float = 60.0
    """Farthest random start distance of a pursuer from the prey."""
    initial_pursuers: tuple[tuple[float, float, float, float], ...] | None = None
    """For ``start='fixed'``: one ``(x, y, theta, v)`` per pursuer."""
    initial_prey: tuple[float, float, float] | None = None
    """For ``start='fixed'``: the prey's ``(x, y, theta)``; ``None`` draws a random heading
    at the origin."""

    # --- capture test ----------------------------------------------------------------------
    capture_tol_r: float = 1.0
    """Capture needs every ``|r_i - r0| <= capture_tol_r`` ..."""
    capture_tol_beta: float = 0.1
    """... and every ``|wrap(beta_i - phi_i)| <= capture_tol_beta`` ..."""
    capture_hold_time: float = 1.0
    """... held for this many seconds without a break."""
    terminate_on_capture: bool = True
    """End the episode (``terminated``) at capture. ``False`` lets it run to ``max_cycles``:
    capture is still detected and reported (``infos["is_success"]`` once it has happened), the
    bonus is paid once, at the first capture, and a team can be judged on holding the ring."""

    # --- reward ----------------------------------------------------------------------------
    reward_error_weight: float = 1.0
    """Weight of the shaping term ``-(min(|e_r|/r0, 10) + |e_beta|/pi)``."""
    reward_precision_weight: float = 1.0
    """Weight of the precision bonus ``exp(-(e_r/tol_r)^2/2 - (e_beta/tol_beta)^2/2)``."""
    reward_control_weight: float = 0.01
    """Weight of the control cost ``-|action|^2`` (normalised actions)."""
    capture_bonus: float = 100.0
    """Paid to every pursuer on the step the prey is captured."""
    reward_sharing: str = "individual"
    """``individual``: each pursuer gets its own terms; ``team``: all get the team mean."""

    # --- observation -----------------------------------------------------------------------
    obs_distance_clip: float = 50.0
    """Distances are observed up to ``obs_distance_clip * r0``; farther ones read as that."""
    obs_version: int = 0
    """Observation layout: ``0``, the 12 fields of ``Hunting-v0``; ``1``, those followed by the
    prey's turn rate, its heading relative to the line of sight, fine-scale errors and the
    velocity across the line of sight (``hunting_env.observation``, ``Hunting-v1``)."""

    def __post_init__(self) -> None:
        for spec in dataclasses.fields(self):  # numpy scalars count as the numbers they hold
            value = getattr(self, spec.name)
            if isinstance(value, (np.integer, np.floating)):
                object.__setattr__(self, spec.name, value.item())
        _require_int(self, "n_pursuers", 2, 32)
        _require_int(self, "substeps", 1, 1000)
        _require_int(self, "max_cycles", 1, 10_000_000)
        for name in ("dt", "a_max", "omega_max", "r0", "capture_tol_r", "capture_tol_beta"):
            _require_float(self, name, low=0.0, strict=True)
        _require_float(self, "dt", low=MIN_DT, high=10.0)
        _require_float(self, "obs_distance_clip", low=1.0, high=MAX_DISTANCE, strict=True)
        # Beyond these the simulation overflows or cannot be counted in steps: refuse them.
        _require_float(self, "v_min", low=-MAX_SPEED, high=MAX_SPEED)
        for name in ("v_max", "prey_speed"):
            _require_float(self, name, low=0.0, high=MAX_SPEED)
        for name in ("a_max", "omega_max", "prey_omega_max", "prey_turn_rate", "prey_k_omega"):
            _require_float(self, name, low=0.0, high=MAX_RATE)
        for name in ("r0", "start_distance_max", "capture_tol_r"):
            _require_float(self, name, low=0.0, high=MAX_DISTANCE)
        _require_float(self, "capture_hold_time", low=0.0, high=MAX_HOLD_TIME)
        _require_float(self, "start_distance_min", low=0.0)
        _require_float(self, "prey_k_omega", low=0.0)
        _require_float(self, "prey_turn_switch_rate", low=0.0)
        _require_float(self, "v_min")
        _require_float(self, "v_max", low=self.v_min, strict=True)
        _require_float(self, "v_max", low=0.0, strict=True)
        _require_float(self, "prey_speed", low=0.0)
        _require_float(self, "prey_omega_max", low=0.0)
        _require_float(self, "prey_turn_rate", low=0.0)
        _require_float(self, "slot_offset")
        _require_float(self, "start_distance_max", low=self.start_distance_min)
        _require_float(self, "capture_hold_time", low=0.0)
        _require_float(self, "capture_tol_beta", low=0.0, high=math.pi, strict=True)
        for name in (
            "reward_error_weight",
            "reward_precision_weight",
            "reward_control_weight",
            "capture_bonus",
        ):
            _require_float(self, name, low=0.0)
        _require_choice(self, "slot_assignment", SLOT_ASSIGNMENTS)
        _require_choice(self, "prey_mode", PREY_MODES)
        _require_choice(self, "start", START_MODES)
        _require_choice(self, "reward_sharing", REWARD_SHARING)
        _require_choice(self, "obs_version", OBS_VERSIONS)
        _require_choice(self, "terminate_on_capture", (True, False))
        self._check_initial_state()

    def _check_initial_state(self) -> None:
        # Lists (from YAML or JSON) become tuples, so that the config stays hashable.
        if self.initial_pursuers is not None:
            object.__setattr__(
                self, "initial_pursuers", tuple(tuple(row) for row in self.initial_pursuers)
            )
        if self.initial_prey is not None:
            object.__setattr__(self, "initial_prey", tuple(self.initial_prey))
        if self.start == "fixed" and self.initial_pursuers is None:
            raise ValueError(
                "HuntingConfig.initial_pursuers is None, but start='fixed' needs one "
                "(x, y, theta, v) per pursuer"
            )
        if self.initial_pursuers is not None:
            rows = self.initial_pursuers
            if len(rows) != self.n_pursuers or any(len(row) != 4 for row in rows):
                raise ValueError(
                    f"HuntingConfig.initial_pursuers={rows!r} must hold n_pursuers="
                    f"{self.n_pursuers} rows of (x, y, theta, v)"
                )
            _require_finite_tuple("initial_pursuers", [value for row in rows for value in row])
            speeds = [row[3] for row in rows]
            if any(not self.v_min <= speed <= self.v_max for speed in speeds):
                raise ValueError(
                    f"HuntingConfig.initial_pursuers speeds {speeds} must lie in "
                    f"[v_min, v_max] = [{self.v_min}, {self.v_max}]"
                )
        if self.initial_prey is not None:
            if len(self.initial_prey) != 3:
                raise ValueError(
                    f"HuntingConfig.initial_prey={self.initial_prey!r} must be (x, y, theta)"
                )
            _require_finite_tuple("initial_prey", self.initial_prey)

    # --- derived quantities -----------------------------------------------------------------
    @property
    def episode_duration(self) -> float:
        """Simulated seconds before truncation: ``max_cycles * dt``."""
        return self.max_cycles * self.dt

    @property
    def pursuer_speed_scale(self) -> float:
        """Largest pursuer speed magnitude, ``max(|v_min|, v_max)``: it normalises speeds."""
        return max(abs(self.v_min), self.v_max)

    @property
    def speed_scale(self) -> float:
        """Largest possible relative speed, ``max(|v_min|, v_max) + v_p``: it normalises rates."""
        return max(abs(self.v_min), self.v_max) + self.prey_speed

    @property
    def slot_spacing(self) -> float:
        """Angle between neighbouring slots, ``2 pi / n`` (eq. 1, corrected)."""
        return 2.0 * math.pi / self.n_pursuers

    @property
    def capture_hold_steps(self) -> int:
        """Consecutive steps in the capture condition that make a capture: the first, plus
        enough to span ``capture_hold_time``."""
        return 1 + math.ceil(self.capture_hold_time / self.dt - 1e-9)

    @property
    def prey_turn_switch_probability(self) -> float:
        """Chance per step that the random turn is redrawn (Poisson process of the given rate)."""
        return -math.expm1(-self.prey_turn_switch_rate * self.dt)

    @functools.cached_property
    def body_speed_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Speed limits ``(n + 1,)`` of the pursuers and the prey (whose speed is constant)."""
        v_min = np.full(self.n_pursuers + 1, self.v_min)
        v_max = np.full(self.n_pursuers + 1, self.v_max)
        v_min[-1] = v_max[-1] = self.prey_speed
        # Read-only: the arrays are cached and shared by every episode of this configuration.
        v_min.setflags(write=False)
        v_max.setflags(write=False)
        return v_min, v_max

    def replace(self, **changes: Any) -> HuntingConfig:
        """A copy with ``changes`` applied (validated); unknown names raise ``ValueError``."""
        _check_names(changes)
        if "n_pursuers" in changes and "initial_pursuers" not in changes:
            if self.initial_pursuers is not None and changes["n_pursuers"] != self.n_pursuers:
                raise ValueError(
                    f"n_pursuers={changes['n_pursuers']} does not match the "
                    f"{len(self.initial_pursuers)} initial_pursuers of this configuration; "
                    "pass initial_pursuers too, or start from a random-start scenario"
                )
        return dataclasses.replace(self, **changes)

    # --- the paper's experiment (section IV) -------------------------------------------------
    @classmethod
    def paper_case_a(cls, unbounded: bool = False, **changes: Any) -> HuntingConfig:
        """The paper's case A: a straight-running prey from the paper's initial state.

        Pursuer ``i`` takes slot ``i`` (the paper's ``phi_i = 2 pi (i - 1) / n``); pass
        ``slot_assignment="nearest"`` for the assignment of least angular travel instead.
        ``unbounded=True`` lifts the limits the paper does not have (:data:`PAPER_UNBOUNDED`).
        """
        bounds = PAPER_UNBOUNDED if unbounded else {}
        return cls(**{**PAPER_SETUP, **bounds, "prey_mode": "straight", **changes})

    @classmethod
    def paper_case_b(cls, unbounded: bool = False, **changes: Any) -> HuntingConfig:
        """The paper's case B: the reactive prey of eq. 26 from the paper's initial state
        (slots and ``unbounded`` as in :meth:`paper_case_a`)."""
        bounds = PAPER_UNBOUNDED if unbounded else {}
        return cls(**{**PAPER_SETUP, **bounds, "prey_mode": "reactive", **changes})

    @classmethod
    def from_scenario(cls, name: str, **changes: Any) -> HuntingConfig:
        """The named scenario of :data:`SCENARIOS`, with ``changes`` applied."""
        if name not in SCENARIOS:
            raise ValueError(f"unknown scenario {name!r}; allowed: {sorted(SCENARIOS)}")
        _check_names(changes)
        return cls(**{**SCENARIOS[name], **changes})


def make_config(
    config: HuntingConfig | None, scenario: str | None, overrides: dict
) -> HuntingConfig:
    """The configuration an environment is built with: a base ``config`` or a ``scenario``
    name, with ``overrides`` (``HuntingConfig`` fields), validated."""
    if config is not None and scenario is not None:
        raise ValueError("pass either config or scenario, not both")
    if config is not None and not isinstance(config, HuntingConfig):
        raise ValueError(f"config must be a HuntingConfig, got {type(config).__name__}")
    if scenario is not None:
        return HuntingConfig.from_scenario(scenario).replace(**overrides)
    return (config or HuntingConfig()).replace(**overrides)


def field_names() -> set[str]:
    """The names of every :class:`HuntingConfig` field."""
    return {f.name for f in dataclasses.fields(HuntingConfig)}


def _check_names(changes: dict[str, Any]) -> None:
    unknown = sorted(set(changes) - field_names())
    if unknown:
        raise ValueError(
            f"unknown HuntingConfig field(s) {unknown}; allowed: {sorted(field_names())}"
        )


_dataclass_init = HuntingConfig.__init__


@functools.wraps(_dataclass_init)
def _init_with_named_errors(self: HuntingConfig, *args: Any, **kwargs: Any) -> None:
    # The generated __init__ raises a bare TypeError for a misspelt name; say what is allowed.
    _check_names(kwargs)
    _dataclass_init(self, *args, **kwargs)


HuntingConfig.__init__ = _init_with_named_errors  # type: ignore[method-assign]


def _require_int(cfg: HuntingConfig, name: str, low: int, high: int) -> None:
    value = getattr(cfg, name)
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ValueError(
            f"HuntingConfig.{name}={value!r} is invalid; allowed: an integer in [{low}, {high}]"
        )


def _require_float(
    cfg: HuntingConfig,
    name: str,
    low: float = -math.inf,
    high: float = math.inf,
    strict: bool = False,
) -> None:
    value = getattr(cfg, name)
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        ok = (value > low if strict else value >= low) and value <= high
    if not ok:
        bracket = "(" if strict else "["
        raise ValueError(
            f"HuntingConfig.{name}={value!r} is invalid; allowed: a finite number in "
            f"{bracket}{low}, {high}]"
        )


def _require_choice(cfg: HuntingConfig, name: str, choices: tuple) -> None:
    value = getattr(cfg, name)
    if isinstance(value, np.generic):  # numpy scalars (from arrays or YAML) count as their value
        value = value.item()
        object.__setattr__(cfg, name, value)
    # ``True == 1``: a flag and a number are never each other's choices.
    if not any(value == c and isinstance(value, bool) == isinstance(c, bool) for c in choices):
        raise ValueError(f"HuntingConfig.{name}={value!r} is invalid; allowed: {list(choices)}")


def _require_finite_tuple(name: str, values: Any) -> None:
    try:
        finite = all(math.isfinite(float(value)) for value in values)
    except (TypeError, ValueError):
        finite = False
    if not finite:
        raise ValueError(f"HuntingConfig.{name} must hold finite numbers, got {values!r}")
