"""The checks of :class:`hunting_env.config.HuntingConfig`'s fields: each raises a
``ValueError`` that names the field, the value and what is allowed."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hunting_env.model.comm import COMM_GRAPHS  # noqa: F401  (re-exported)
from hunting_env.observe.observation import measured_fields

# Limits beyond which the simulation overflows or cannot count its steps: the shortest control
# period (s), the largest speed (m/s), rate bound or gain, distance (m or multiples of r0) and
# capture hold time (s).
MIN_DT, MAX_SPEED, MAX_RATE, MAX_DISTANCE, MAX_HOLD_TIME = 1e-6, 1e4, 1e6, 1e6, 1e9

MAX_REWARD_WEIGHT = 1e6
"""The largest reward weight or bonus: beyond it a team's reward could overflow to infinity."""

MAX_OBSTACLES = 64


def require_int(cfg, name: str, low: int, high: int) -> None:
    value = getattr(cfg, name)
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ValueError(
            f"HuntingConfig.{name}={value!r} is invalid; allowed: an integer in [{low}, {high}]"
        )


def require_float(
    cfg,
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


def require_choice(cfg, name: str, choices: tuple) -> None:
    value = getattr(cfg, name)
    if isinstance(value, np.generic):  # numpy scalars (from arrays or YAML) count as their value
        value = value.item()
        object.__setattr__(cfg, name, value)
    # ``True == 1`` and ``1.0 == 1``: a choice is only ever a value of its own type (a flag is
    # no number, a float no integer), so that a field holds what its readers expect
    if not any(type(value) is type(c) and value == c for c in choices):
        raise ValueError(f"HuntingConfig.{name}={value!r} is invalid; allowed: {list(choices)}")


def require_finite_tuple(name: str, values: Any) -> None:
    try:
        finite = all(math.isfinite(float(value)) for value in values)
    except (TypeError, ValueError):
        finite = False
    if not finite:
        raise ValueError(f"HuntingConfig.{name} must hold finite numbers, got {values!r}")


def require_limit(cfg, name: str, low: float, high: float) -> None:
    """A pursuer limit (``a_max``, ``omega_max``, ``v_max``): one number in ``(low, high]``
    for the whole team, or one per pursuer (stored as a tuple of floats)."""
    value = getattr(cfg, name)
    if isinstance(value, np.ndarray) and value.ndim == 0:  # a numpy scalar is its number
        value = value.item()
        object.__setattr__(cfg, name, value)
    if isinstance(value, (list, tuple, np.ndarray)):
        values = tuple(value.tolist() if isinstance(value, np.ndarray) else value)
        allowed = f"allowed: one number in ({low}, {high}], or n_pursuers={cfg.n_pursuers} of them"
        if len(values) != cfg.n_pursuers:
            raise ValueError(f"HuntingConfig.{name}={value!r} has {len(values)} values; {allowed}")
        for index, item in enumerate(values):
            ok = isinstance(item, (int, float, np.integer, np.floating)) and not isinstance(
                item, bool
            )
            if not ok or not math.isfinite(item) or not low < item <= high:
                raise ValueError(
                    f"HuntingConfig.{name}[{index}]={item!r} (pursuer_{index}) is invalid; "
                    f"{allowed}"
                )
        object.__setattr__(cfg, name, tuple(float(item) for item in values))
    else:
        require_float(cfg, name, low=low, high=high, strict=True)


def _number(value: Any) -> float:
    """A standard deviation as a float; a flag (``True``) is not a number here."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.number)):
        raise TypeError(value)
    return float(value)


def require_sensing_noise(cfg, fields: tuple[str, ...]) -> None:
    """``sensing_noise``: pairs ``(field name, sigma)`` (or a mapping) of fields ``fields``
    (those measured in any observation version of ``cfg``: a version-1 field's noise is kept,
    and applies when the task is observed in version 1), each sigma a finite number >= 0;
    stored as a sorted tuple of pairs."""
    value = cfg.sensing_noise
    try:
        pairs = value.items() if isinstance(value, dict) else value
        pairs = tuple(sorted((str(name), _number(sigma)) for name, sigma in pairs))
    except (TypeError, ValueError):
        raise ValueError(
            f"HuntingConfig.sensing_noise={value!r} is invalid; allowed: a mapping (or pairs) of "
            "observation field names to standard deviations"
        ) from None
    for name, sigma in pairs:
        if name not in fields:
            raise ValueError(
                f"HuntingConfig.sensing_noise names the field {name!r}, which this "
                f"configuration does not observe in any observation version; allowed: "
                f"{list(fields)}"
            )
        if not math.isfinite(sigma) or sigma < 0.0:
            raise ValueError(
                f"HuntingConfig.sensing_noise[{name!r}]={sigma!r} is invalid; allowed: a "
                "finite standard deviation >= 0, in the field's own (normalised) units"
            )
    if len({name for name, _ in pairs}) != len(pairs):
        raise ValueError(f"HuntingConfig.sensing_noise={value!r} names a field twice")
    object.__setattr__(cfg, "sensing_noise", pairs)


def check_initial_state(self) -> None:
    """The fixed start: one ``(x, y, theta, v)`` per pursuer within the speed limits, and
    the prey's ``(x, y, theta)``."""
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
        require_finite_tuple("initial_pursuers", [value for row in rows for value in row])
        speeds = [row[3] for row in rows]
        tops = self.pursuer_limits[:, 2].tolist()
        if any(not self.v_min <= speed <= top for speed, top in zip(speeds, tops)):
            raise ValueError(
                f"HuntingConfig.initial_pursuers speeds {speeds} must lie in "
                f"[v_min, v_max] = [{self.v_min}, {self.v_max}]"
            )
    if self.initial_prey is not None:
        if len(self.initial_prey) != 3:
            raise ValueError(
                f"HuntingConfig.initial_prey={self.initial_prey!r} must be (x, y, theta)"
            )
        require_finite_tuple("initial_prey", self.initial_prey)


def check_relations(cfg) -> None:
    """What relates fields to each other, after each field has been checked on its own: the
    fixed start, the arena's room for the starts, the fields the sensing noise names, the
    prey's top speed, and the ranges of the sensing delay and dropout."""
    check_initial_state(cfg)
    check_arena(cfg)
    require_sensing_noise(cfg, measured_fields(cfg, every_version=True))
    if 0.0 < cfg.prey_v_max < cfg.prey_speed:
        raise ValueError(
            f"HuntingConfig.prey_v_max={cfg.prey_v_max!r} is below prey_speed="
            f"{cfg.prey_speed!r}, the speed the prey starts at; allowed: 0 (the top speed is "
            "prey_speed) or a value >= prey_speed"
        )
    for name in ("sensing_delay", "sensing_dropout"):
        low, high = getattr(cfg, name), getattr(cfg, f"{name}_max")
        if 0 < high < low:
            raise ValueError(
                f"HuntingConfig.{name}_max={high!r} is invalid; allowed: 0 (every episode has "
                f"{name}={low!r}) or a value >= {name}, the range episodes draw from"
            )


def check_arena(self) -> None:
    """An arena leaves room for the starts inside its walls."""
    if self.arena_half_width > 0.0:
        room = self.arena_half_width - self.robot_radius
        prey = (0.0, 0.0) if self.initial_prey is None else tuple(self.initial_prey[:2])
        # random starts lie within start_distance_max of the prey's start, in every direction
        reach = max(abs(prey[0]), abs(prey[1])) + self.start_distance_max
        if self.start == "random" and reach >= room:
            raise ValueError(
                f"HuntingConfig.arena_half_width={self.arena_half_width} leaves no room for "
                f"random starts up to start_distance_max={self.start_distance_max} from the "
                f"prey's start {prey}; allowed: arena_half_width > max(|x|, |y|) of the prey's "
                f"start + start_distance_max + robot_radius = {reach + self.robot_radius}"
            )
        starts = [row[:2] for row in self.initial_pursuers or ()]
        starts += [self.initial_prey[:2]] if self.initial_prey is not None else []
        if self.start == "fixed" and any(max(abs(x), abs(y)) >= room for x, y in starts):
            raise ValueError(
                f"HuntingConfig.arena_half_width={self.arena_half_width}: the fixed start "
                f"positions {starts} must lie inside the arena, |x|, |y| < {room}"
            )
