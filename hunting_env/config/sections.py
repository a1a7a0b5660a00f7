"""The sections of a hunting task's configuration, each a frozen dataclass whose fields
declare what they allow (:mod:`hunting_env.config.fields`).

:class:`hunting_env.config.HuntingConfig` is all of them at once, with flat field names
(``HuntingConfig(prey_speed=12.0)``, ``cfg.prey_speed``); ``cfg.prey`` is its
:class:`PreyConfig`, and so on for every section in :data:`SECTIONS`. A section is checked on
its own when it is made; the configuration checks every field once, then what relates them.
Lengths are in metres, times in seconds, angles in radians.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from hunting_env.config.checks import (
    COMM_GRAPHS,
    MAX_DISTANCE,
    MAX_HOLD_TIME,
    MAX_OBSTACLES,
    MAX_RATE,
    MAX_REWARD_WEIGHT,
    MAX_SPEED,
    MIN_DT,
)
from hunting_env.config.fields import check_fields, choice, free, integer, limit, number
from hunting_env.model.prey import PREY_ACTIONS, PREY_MODES

SLOT_ASSIGNMENTS = ("fixed", "nearest")
START_MODES = ("random", "fixed")
REWARD_SHARING = ("individual", "team")
REWARD_VERSIONS = (1, 2)
OBS_VERSIONS = (0, 1)
PREY_OBS_VERSIONS = (0, 1)
"""The prey's observation layouts: ``0`` every pursuer, ``1`` the nearest and a team summary."""
"""Observation layouts: ``0`` for ``Hunting-v0``, ``1`` for ``Hunting-v1``."""


class Section:
    """What every section does when it is made: check each of its fields once."""

    def __post_init__(self) -> None:
        check_fields(self)


@dataclass(frozen=True)
class TeamConfig(Section):
    """The team and its timing: how many pursuers, the control period, the episode's length,
    and each pursuer's limits (ours: the paper has none)."""

    n_pursuers: int = integer(3, 2, 32)
    """Number of pursuers ``n`` (2 to 32)."""
    dt: float = number(0.1, MIN_DT, 10.0)
    """Control period: each action is held for ``dt`` seconds."""
    substeps: int = integer(1, 1, 1000)
    """Integration substeps per control period (RK4 each); prey steering is updated per substep."""
    max_cycles: int = integer(500, 1, 10_000_000)
    """Steps before the episode is truncated."""

    # --- pursuer limits (ours: the paper has none) -----------------------------------------
    a_max: float | tuple[float, ...] = limit(10.0, 0.0, MAX_RATE)
    """Acceleration bound ``|a| <= a_max`` (m/s^2); an action of +-1 maps to +-a_max. One
    value for the team, or one per pursuer (a mixed team, whose observation then carries each
    pursuer's limits: ``hunting_env.observe.world_observation``)."""
    omega_max: float | tuple[float, ...] = limit(3.0, 0.0, MAX_RATE)
    """Turn-rate bound ``|omega| <= omega_max`` (rad/s); an action of +-1 maps to +-omega_max.
    One value, or one per pursuer."""
    v_min: float = number(0.0, -MAX_SPEED, MAX_SPEED)
    """Lowest pursuer speed (m/s); negative values allow reversing."""
    v_max: float | tuple[float, ...] = limit(20.0, lambda cfg: max(cfg.v_min, 0.0), MAX_SPEED)
    """Highest pursuer speed (m/s). One value, or one per pursuer."""


@dataclass(frozen=True)
class FormationConfig(Section):
    """The desired encirclement (eq. 1): the circle's radius and the slots on it."""

    r0: float = number(10.0, 0.0, MAX_DISTANCE, above=True)
    """Radius of the desired circle around the prey."""
    slot_assignment: str = choice("nearest", SLOT_ASSIGNMENTS)
    """``fixed``: pursuer ``i`` takes slot ``i``; ``nearest``: the assignment, made at reset,
    that minimises the total angular travel."""
    slot_offset: float = number(0.0)
    """``phi_0``: the bearing of slot 0; slot ``k`` is at ``phi_0 + 2 pi k / n``."""


@dataclass(frozen=True)
class PreyConfig(Section):
    """The prey: its behaviour, speed and steering (eq. 26)."""

    prey_mode: str = choice("reactive", PREY_MODES)
    """One of :data:`PREY_MODES`."""
    prey_speed: float = number(10.0, 0.0, MAX_SPEED)
    """The prey's constant speed ``v_p``."""
    prey_k_omega: float = number(1.0, 0.0, MAX_RATE)
    """Steering gain ``K_omega`` of the reactive escape (eq. 26), in 1/s."""
    prey_omega_max: float = number(1.0, 0.0, MAX_RATE)
    """Bound on the prey's turn rate ``|omega_p|`` from every behaviour combined."""
    prey_turn_rate: float = number(0.5, 0.0, MAX_RATE)
    """Largest random turn rate of the ``random`` and ``reactive_noisy`` behaviours (rad/s)."""
    prey_turn_switch_rate: float = number(0.5, 0.0)
    """Mean number of random-turn changes per second (a Poisson process)."""
    prey_action: str = choice("turn", PREY_ACTIONS)
    """What a prey that is an agent (``prey_mode="agent"``) controls: ``turn``, its turn rate
    at the constant ``prey_speed``; ``turn_and_speed``, its acceleration and its turn rate, its
    speed kept within ``[0, prey_v_max]`` from ``prey_speed`` at reset. Scripted preys keep
    ``prey_speed`` either way."""
    prey_a_max: float = number(10.0, 0.0, MAX_RATE)
    """With ``prey_action="turn_and_speed"``: the prey's acceleration bound (m/s^2); an action
    of +-1 maps to +-prey_a_max."""
    prey_v_max: float = number(0.0, 0.0, MAX_SPEED)
    """With ``prey_action="turn_and_speed"``: the prey's top speed (m/s), at least
    ``prey_speed``; 0 makes it ``prey_speed``."""


@dataclass(frozen=True)
class StartConfig(Section):
    """The starting state of every episode."""

    start: str = choice("random", START_MODES)
    """``random``: pursuers at random bearings and distances, random headings, speed 0;
    ``fixed``: the positions given in ``initial_pursuers`` and ``initial_prey``."""
    start_distance_min: float = number(20.0, 0.0)
    """Closest random start distance of a pursuer from the prey."""
    start_distance_max: float = number(60.0, "start_distance_min", MAX_DISTANCE)
    """Farthest random start distance of a pursuer from the prey."""
    initial_pursuers: tuple[tuple[float, float, float, float], ...] | None = free(None)
    """For ``start='fixed'``: one ``(x, y, theta, v)`` per pursuer."""
    initial_prey: tuple[float, float, float] | None = free(None)
    """For ``start='fixed'``: the prey's ``(x, y, theta)``; ``None`` draws a random heading
    at the origin."""


@dataclass(frozen=True)
class CaptureConfig(Section):
    """The capture test and what it ends."""

    capture_tol_r: float = number(1.0, 0.0, MAX_DISTANCE, above=True)
    """Capture needs every ``|r_i - r0| <= capture_tol_r`` ..."""
    capture_tol_beta: float = number(0.1, 0.0, math.pi, above=True)
    """... and every ``|wrap(beta_i - phi_i)| <= capture_tol_beta`` ..."""
    capture_hold_time: float = number(1.0, 0.0, MAX_HOLD_TIME)
    """... held for this many seconds without a break."""
    terminate_on_capture: bool = choice(True, (True, False))
    """End the episode (``terminated``) at capture. ``False`` lets it run to ``max_cycles``:
    capture is still detected and reported (``infos["is_success"]`` once it has happened), the
    bonus is paid once, at the first capture, and a team can be judged on holding the ring."""


@dataclass(frozen=True)
class RewardConfig(Section):
    """The pursuers' reward: its version, its terms and their weights
    (docs/environments/hunting.md, "Rewards"; ``hunting_env.model.reward``). Each version reads
    weights of its own (setting the other version's is refused) and both read the control
    cost and the sharing."""

    reward_error_weight: float = number(1.0, 0.0, MAX_REWARD_WEIGHT)
    """Version 1: weight of the shaping term ``-(min(|e_r|/r0, 10) + |e_beta|/pi)``."""
    reward_precision_weight: float = number(1.0, 0.0, MAX_REWARD_WEIGHT)
    """Version 1: weight of the precision bonus
    ``exp(-(e_r/tol_r)^2/2 - (e_beta/tol_beta)^2/2)``."""
    reward_control_weight: float = number(0.01, 0.0, MAX_REWARD_WEIGHT)
    """Both versions: weight of the control cost ``-|action|^2`` (normalised actions)."""
    capture_bonus: float = number(100.0, 0.0, MAX_REWARD_WEIGHT)
    """Version 1: paid to every pursuer on the step the prey is captured."""
    reward_sharing: str = choice("individual", REWARD_SHARING)
    """``individual``: each pursuer gets its own terms; ``team``: all get the team mean."""
    reward_version: int = choice(2, REWARD_VERSIONS)
    """``2`` (the default, ``Hunting-v2``): the per-step decrease of each pursuer's formation
    error (potential-based shaping), a bounded cost of being away from the slot, and a capture
    reward on the same scale, so that capturing is the optimum; ``1``: the reward of
    ``Hunting-v0`` and ``-v1``, kept bit for bit."""
    shaping_weight: float = number(5.0, 0.0, MAX_REWARD_WEIGHT)
    """Version 2: weight of the per-step decrease of the distance from the slot in units of
    ``r0`` (``hunting_env.model.reward.slot_distance``): at most ``(v_max + v_p) dt / r0`` times
    the weight in a step, 1.5 at the defaults."""
    slot_weight: float = number(0.05, 0.0, MAX_REWARD_WEIGHT)
    """Version 2: weight of the per-step cost ``1 - exp(-(e_r/tol_r)^2/2 - (e_beta/tol_beta)^2/2)``,
    zero in the slot and at most the weight."""
    capture_reward: float = number(10.0, 0.0, MAX_REWARD_WEIGHT)
    """Version 2: paid to every pursuer on the step the prey is captured."""
    contact_weight: float = number(0.1, 0.0, MAX_REWARD_WEIGHT)
    """Version 2: paid, negated, by a pursuer for each step in which it touched an obstacle, a
    wall or another pursuer (version 1: ``reward_collision_weight``)."""


REWARD_WEIGHTS = {
    1: (
        "reward_error_weight",
        "reward_precision_weight",
        "capture_bonus",
        "reward_collision_weight",
    ),
    2: ("shaping_weight", "slot_weight", "capture_reward", "contact_weight"),
}
"""The weights each reward version reads alone (``reward_control_weight`` is both's)."""


def check_reward_weights(cfg) -> None:
    """A weight of the other reward version, set away from its default, would change nothing:
    refused, naming the version that reads it."""
    defaults = {f.name: f.default for f in dataclasses.fields(cfg)}
    for version, names in REWARD_WEIGHTS.items():
        if version == cfg.reward_version:
            continue
        for name in names:
            if getattr(cfg, name) != defaults[name]:
                raise ValueError(
                    f"HuntingConfig.{name}={getattr(cfg, name)!r} is a weight of reward version "
                    f"{version}, which reward_version={cfg.reward_version!r} does not read; "
                    f"allowed: reward_version={version}, or version {cfg.reward_version}'s "
                    f"weights {', '.join(REWARD_WEIGHTS[cfg.reward_version])}"
                )


@dataclass(frozen=True)
class ObservationConfig(Section):
    """The observation's layout and scale."""

    obs_distance_clip: float = number(50.0, 1.0, MAX_DISTANCE, above=True)
    """Distances are observed up to ``obs_distance_clip * r0``; farther ones read as that."""
    obs_version: int = choice(0, OBS_VERSIONS)
    """Observation layout: ``0``, the 12 fields of ``Hunting-v0``; ``1``, those followed by the
    prey's turn rate, its heading relative to the line of sight, fine-scale errors and the
    velocity across the line of sight (``hunting_env.observe.observation``, ``Hunting-v1``)."""
    prey_obs_version: int = choice(0, PREY_OBS_VERSIONS)
    """An agent prey's observation layout (``hunting_env.observe.prey_observation``): ``0``,
    every pursuer's block (``2 + 7 n`` values, one team size per policy); ``1``, the
    ``prey_obs_nearest`` nearest pursuers' blocks and a summary of the whole team, the same
    size at every team size."""
    prey_obs_nearest: int = integer(3, 1, 32)
    """With ``prey_obs_version=1``: how many of the nearest pursuers the prey sees block by
    block (fewer pursuers: the missing blocks read as absent)."""


@dataclass(frozen=True)
class WorldConfig(Section):
    """The world: obstacles, walls and contacts (off by default; docs/model.md, "The world")."""

    obstacle_count: int = integer(0, 0, MAX_OBSTACLES)
    """Static circular obstacles, placed anew at every reset (0 to 64)."""
    obstacle_radius_min: float = number(2.0, 0.0, MAX_DISTANCE, above=True)
    """Smallest obstacle radius (m); radii are uniform in ``[min, max]``."""
    obstacle_radius_max: float = number(5.0, "obstacle_radius_min", MAX_DISTANCE)
    """Largest obstacle radius (m)."""
    obstacle_spread: float = number(60.0, 0.0, MAX_DISTANCE, above=True)
    """On the open plane, obstacle centres are drawn in the square of this half-width (m)
    around the prey's start; in an arena, anywhere inside it."""
    arena_half_width: float = number(0.0, 0.0, MAX_DISTANCE)
    """A square arena ``|x|, |y| <= arena_half_width`` (m) around the origin with walls; ``0``,
    the open plane."""
    robot_radius: float = number(0.0, 0.0, MAX_DISTANCE)
    """Every robot's body radius (m) for contacts; with ``0`` pursuers never touch each other
    (obstacles and walls still stop a point robot)."""
    reward_collision_weight: float = number(1.0, 0.0, MAX_REWARD_WEIGHT)
    """Paid, negated, by a pursuer for each step in which it touched an obstacle, a wall or
    another pursuer (``infos["collisions"]``)."""
    prey_avoid_range: float = number(20.0, 0.0, MAX_DISTANCE)
    """The nearest point of each obstacle and wall closer than this (m) to the prey counts as
    one more threat in the reactive escape (eq. 26); ``0`` turns the avoidance off."""
    obs_obstacles: int = integer(0, 0, 16)
    """How many of the nearest obstacles each pursuer observes (0 to 16)."""
    obstacle_sensing_range: float = number(30.0, 0.0, MAX_DISTANCE, above=True)
    """Obstacles and walls farther than this from a pursuer (m) are observed as absent."""


@dataclass(frozen=True)
class SensingConfig(Section):
    """Sensing: noise, delay, dropped measurements, and what a pursuer remembers (its past
    observations and actions; off by default)."""

    sensing_noise: tuple[tuple[str, float], ...] = free(())
    """Gaussian noise on observed fields: ``{field name: sigma}`` (or pairs), sigma in the
    field's own normalised units; the noisy value is kept within the field's bounds."""
    sensing_delay: int = integer(0, 0, 100)
    """Each pursuer observes the measurement of this many control periods ago (0 to 100)."""
    sensing_dropout: float = number(0.0, 0.0, 0.99)
    """Chance per step that a pursuer's measurement is lost; it then keeps its last one."""
    sensing_delay_max: int = integer(0, 0, 100)
    """Above ``sensing_delay``, each episode draws its own delay, uniformly from
    ``sensing_delay`` to this (domain randomisation, from the episode's seed); ``0``, every
    episode has ``sensing_delay``."""
    sensing_dropout_max: float = number(0.0, 0.0, 0.99)
    """Above ``sensing_dropout``, each episode draws its own chance of a lost measurement,
    uniformly from ``sensing_dropout`` to this; ``0``, every episode has ``sensing_dropout``."""
    obs_last_actions: int = integer(0, 0, 16)
    """Each pursuer also observes its own last this many actions (0 to 16), exactly: with a
    delay of ``k`` periods, the delayed measurement and the last ``k`` actions make the
    observation Markov again."""
    obs_history: int = integer(0, 0, 16)
    """Each pursuer also observes what it measured at its last this many steps (0 to 16), as
    the fields ``PAST_j_<FIELD>`` (``j = 1`` the step before): a stack of past observations,
    the cheap form of memory (``hunting_env.observe.sensing``)."""


@dataclass(frozen=True)
class CommConfig(Section):
    """Communication: over whom the team terms are summed (all-to-all by default)."""

    comm_graph: str = choice("all", COMM_GRAPHS)
    """One of :data:`COMM_GRAPHS`: over whom the team terms of the observation, and so the
    cooperative law, are summed."""
    comm_radius: float = number(50.0, 0.0, MAX_DISTANCE, above=True)
    """For ``comm_graph="disk"``: pursuers closer than this (m) hear each other."""


SECTIONS = {
    "team": TeamConfig,
    "formation": FormationConfig,
    "prey": PreyConfig,
    "initial_state": StartConfig,
    "capture": CaptureConfig,
    "reward": RewardConfig,
    "observation": ObservationConfig,
    "world": WorldConfig,
    "sensing": SensingConfig,
    "comm": CommConfig,
}
"""Each section by its name, in the order of the configuration's fields."""
