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

from hunting_env.config.checks import (  # noqa: F401  (re-exported)
    COMM_GRAPHS,
    MAX_DISTANCE,
    MAX_HOLD_TIME,
    MAX_OBSTACLES,
    MAX_RATE,
    MAX_REWARD_WEIGHT,
    MAX_SPEED,
    MIN_DT,
    check_initial_state,
    check_world,
    require_choice,
    require_float,
    require_int,
    require_limit,
)
from hunting_env.config.scenarios import PAPER_SETUP, PAPER_UNBOUNDED, SCENARIOS
from hunting_env.model.prey import PREY_MODES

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
    a_max: float | tuple[float, ...] = 10.0
    """Acceleration bound ``|a| <= a_max`` (m/s^2); an action of +-1 maps to +-a_max. One
    value for the team, or one per pursuer (a mixed team, whose observation then carries each
    pursuer's limits: ``hunting_env.observe.world_observation``)."""
    omega_max: float | tuple[float, ...] = 3.0
    """Turn-rate bound ``|omega| <= omega_max`` (rad/s); an action of +-1 maps to +-omega_max.
    One value, or one per pursuer."""
    v_min: float = 0.0
    """Lowest pursuer speed (m/s); negative values allow reversing."""
    v_max: float | tuple[float, ...] = 20.0
    """Highest pursuer speed (m/s). One value, or one per pursuer."""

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
    velocity across the line of sight (``hunting_env.observe.observation``, ``Hunting-v1``)."""

    # --- the world: obstacles, walls, contacts (off by default; docs/model.md, "The world") ---
    obstacle_count: int = 0
    """Static circular obstacles, placed anew at every reset (0 to 64)."""
    obstacle_radius_min: float = 2.0
    """Smallest obstacle radius (m); radii are uniform in ``[min, max]``."""
    obstacle_radius_max: float = 5.0
    """Largest obstacle radius (m)."""
    obstacle_spread: float = 60.0
    """On the open plane, obstacle centres are drawn in the square of this half-width (m)
    around the prey's start; in an arena, anywhere inside it."""
    arena_half_width: float = 0.0
    """A square arena ``|x|, |y| <= arena_half_width`` (m) around the origin with walls; ``0``,
    the open plane."""
    robot_radius: float = 0.0
    """Every robot's body radius (m) for contacts; with ``0`` pursuers never touch each other
    (obstacles and walls still stop a point robot)."""
    reward_collision_weight: float = 1.0
    """Paid, negated, by a pursuer for each step in which it touched an obstacle, a wall or
    another pursuer (``infos["collisions"]``)."""
    prey_avoid_range: float = 20.0
    """The nearest point of each obstacle and wall closer than this (m) to the prey counts as
    one more threat in the reactive escape (eq. 26); ``0`` turns the avoidance off."""
    obs_obstacles: int = 0
    """How many of the nearest obstacles each pursuer observes (0 to 16)."""
    obstacle_sensing_range: float = 30.0
    """Obstacles and walls farther than this from a pursuer (m) are observed as absent."""

    # --- sensing (off by default) ------------------------------------------------------------
    sensing_noise: tuple[tuple[str, float], ...] = ()
    """Gaussian noise on observed fields: ``{field name: sigma}`` (or pairs), sigma in the
    field's own normalised units; the noisy value is kept within the field's bounds."""
    sensing_delay: int = 0
    """Each pursuer observes the measurement of this many control periods ago (0 to 100)."""
    sensing_dropout: float = 0.0
    """Chance per step that a pursuer's measurement is lost; it then keeps its last one."""
    obs_last_actions: int = 0
    """Each pursuer also observes its own last this many actions (0 to 16), exactly: with a
    delay of ``k`` periods, the delayed measurement and the last ``k`` actions make the
    observation Markov again."""

    # --- communication (all-to-all by default) ----------------------------------------------
    comm_graph: str = "all"
    """One of :data:`COMM_GRAPHS`: over whom the team terms of the observation, and so the
    cooperative law, are summed."""
    comm_radius: float = 50.0
    """For ``comm_graph="disk"``: pursuers closer than this (m) hear each other."""

    def __post_init__(self) -> None:
        for spec in dataclasses.fields(self):  # numpy scalars count as the numbers they hold
            value = getattr(self, spec.name)
            if isinstance(value, (np.integer, np.floating)):
                object.__setattr__(self, spec.name, value.item())
        require_int(self, "n_pursuers", 2, 32)
        require_int(self, "substeps", 1, 1000)
        require_int(self, "max_cycles", 1, 10_000_000)
        for name in ("dt", "r0", "capture_tol_r", "capture_tol_beta"):
            require_float(self, name, low=0.0, strict=True)
        require_float(self, "dt", low=MIN_DT, high=10.0)
        require_float(self, "obs_distance_clip", low=1.0, high=MAX_DISTANCE, strict=True)
        # Beyond these the simulation overflows or cannot be counted in steps: refuse them.
        require_float(self, "v_min", low=-MAX_SPEED, high=MAX_SPEED)
        require_float(self, "prey_speed", low=0.0, high=MAX_SPEED)
        require_limit(self, "a_max", 0.0, MAX_RATE)
        require_limit(self, "omega_max", 0.0, MAX_RATE)
        require_limit(self, "v_max", max(self.v_min, 0.0), MAX_SPEED)
        for name in ("prey_omega_max", "prey_turn_rate", "prey_k_omega"):
            require_float(self, name, low=0.0, high=MAX_RATE)
        for name in ("r0", "start_distance_max", "capture_tol_r"):
            require_float(self, name, low=0.0, high=MAX_DISTANCE)
        require_float(self, "capture_hold_time", low=0.0, high=MAX_HOLD_TIME)
        require_float(self, "start_distance_min", low=0.0)
        require_float(self, "prey_k_omega", low=0.0)
        require_float(self, "prey_turn_switch_rate", low=0.0)
        require_float(self, "v_min")
        require_float(self, "prey_speed", low=0.0)
        require_float(self, "prey_omega_max", low=0.0)
        require_float(self, "prey_turn_rate", low=0.0)
        require_float(self, "slot_offset")
        require_float(self, "start_distance_max", low=self.start_distance_min)
        require_float(self, "capture_hold_time", low=0.0)
        require_float(self, "capture_tol_beta", low=0.0, high=math.pi, strict=True)
        for name in (
            "reward_error_weight",
            "reward_precision_weight",
            "reward_control_weight",
            "capture_bonus",
            "reward_collision_weight",
        ):
            # bounded so that every reward stays finite, whatever else is configured
            require_float(self, name, low=0.0, high=MAX_REWARD_WEIGHT)
        require_choice(self, "slot_assignment", SLOT_ASSIGNMENTS)
        require_choice(self, "prey_mode", PREY_MODES)
        require_choice(self, "start", START_MODES)
        require_choice(self, "reward_sharing", REWARD_SHARING)
        require_choice(self, "obs_version", OBS_VERSIONS)
        require_choice(self, "terminate_on_capture", (True, False))
        check_initial_state(self)
        check_world(self)

    # --- derived quantities -----------------------------------------------------------------
    @functools.cached_property
    def pursuer_limits(self) -> np.ndarray:
        """``(n, 3)``, read-only: each pursuer's ``(a_max, omega_max, v_max)``."""
        limits = np.empty((self.n_pursuers, 3))
        for column, name in enumerate(("a_max", "omega_max", "v_max")):
            limits[:, column] = getattr(self, name)
        limits.setflags(write=False)
        return limits

    @property
    def is_mixed_team(self) -> bool:
        """Whether a limit is given per pursuer (the observation then carries them)."""
        return any(isinstance(getattr(self, n), tuple) for n in ("a_max", "omega_max", "v_max"))

    @property
    def has_world(self) -> bool:
        """Whether obstacles, walls or robot bodies make contacts possible."""
        return self.obstacle_count > 0 or self.arena_half_width > 0.0 or self.robot_radius > 0.0

    @property
    def has_sensing(self) -> bool:
        """Whether noise, delay, dropped measurements or remembered actions change what the
        pursuers observe (``hunting_env.observe.sensing``)."""
        noisy = any(sigma > 0.0 for _, sigma in self.sensing_noise)
        delayed = self.sensing_delay > 0 or self.sensing_dropout > 0.0
        return noisy or delayed or self.obs_last_actions > 0

    @property
    def episode_duration(self) -> float:
        """Simulated seconds before truncation: ``max_cycles * dt``."""
        return self.max_cycles * self.dt

    @property
    def pursuer_speed_scale(self) -> float:
        """Largest pursuer speed magnitude, ``max(|v_min|, v_max)`` (the team's largest
        ``v_max``): it normalises speeds."""
        return max(abs(self.v_min), float(self.pursuer_limits[:, 2].max()))

    @property
    def speed_scale(self) -> float:
        """Largest possible relative speed, ``max(|v_min|, v_max) + v_p``: it normalises rates."""
        return self.pursuer_speed_scale + self.prey_speed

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
    def body_limits(self) -> np.ndarray:
        """``(n + 1, 4)``, read-only: each body's ``(a_max, omega_max, v_min, v_max)``, the
        pursuers' rows first (:attr:`pursuer_limits`, ``v_min``) and the prey's last. The prey
        runs at its constant speed (``v_min = v_max = prey_speed``, eq. 26 steers it up to
        ``prey_omega_max``), which is data here and nowhere code."""
        limits = np.empty((self.n_pursuers + 1, 4))
        limits[:-1, [0, 1, 3]] = self.pursuer_limits
        limits[:-1, 2] = self.v_min
        limits[-1] = (0.0, self.prey_omega_max, self.prey_speed, self.prey_speed)
        # Read-only: cached and shared by every episode of this configuration.
        limits.setflags(write=False)
        return limits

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
