"""The batched hunting simulator as pure functions: initial state, transition, measurement.

Every array has a leading batch axis ``B`` (independent episodes stepped together). Bodies are
stored together in ``bodies (B, n + 1, 4)``: pursuers ``0 .. n-1``, then the prey at index ``n``,
so that one integration call advances them all. Nothing here holds a random generator or mutates
its inputs: randomness enters as arrays of uniforms drawn by the caller (see ``batched.py``).

The model: docs/model.md, "The episode".
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from hunting_env.model import prey as prey_law
from hunting_env.model.compiled import njit
from hunting_env.model.dynamics import STATE_DIM, THETA, V, X, Y, integrate_unicycle
from hunting_env.model.formation import assign_slots
from hunting_env.model.noise import counter_uniform
from hunting_env.model.relative import Relative, formation_errors, relative_kinematics
from hunting_env.model.world import place_obstacles, resolve_contacts, threat_count, threat_points

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig


class HuntingState(NamedTuple):
    """The state of ``B`` episodes."""

    bodies: np.ndarray
    """``(B, n + 1, 4)`` float64: ``(x, y, theta, v)`` of the pursuers, then the prey."""
    controls: np.ndarray
    """``(B, n + 1, 2)`` float64: the effective ``(a, omega)`` of the last step, per body."""
    slots: np.ndarray
    """``(B, n)`` float64: each pursuer's slot bearing ``phi_i``."""
    prey_mode: np.ndarray
    """``(B,)`` int64: the episode's prey behaviour, its code in ``prey.prey_behaviours()``."""
    prey_random_turn: np.ndarray
    """``(B,)`` float64: the current value of the random-turn process."""
    noise_key: np.ndarray
    """``(B,)`` uint64: the key of the episode's counter-based noise (``noise.py``)."""
    step: np.ndarray
    """``(B,)`` int64: steps taken in the episode."""
    hold_steps: np.ndarray
    """``(B,)`` int64: consecutive steps, up to now, at which the capture condition held."""
    obstacles: np.ndarray
    """``(B, K, 3)`` float64: the episode's obstacles ``(x, y, radius)`` (``world.py``)."""
    contacts: np.ndarray
    """``(B, n)`` bool: which pursuers touched an obstacle, a wall or another pursuer during
    the last step."""

    @property
    def pursuers(self) -> np.ndarray:
        """``(B, n, 4)`` view of the pursuers' states."""
        return self.bodies[:, :-1]

    @property
    def prey(self) -> np.ndarray:
        """``(B, 4)`` view of the prey's state."""
        return self.bodies[:, -1]


class Measurement(NamedTuple):
    """What the observation, the reward and the capture test read from a state."""

    rel: Relative
    """Relative kinematics, each ``(B, n)``."""
    err_r: np.ndarray
    """``(B, n)``: distance error ``r_i - r0``."""
    err_beta: np.ndarray
    """``(B, n)``: wrapped line-of-sight error ``beta_i - phi_i``."""


def draws_per_episode(cfg: HuntingConfig) -> int:
    """How many uniforms :func:`initial_state` takes per episode from the episode's generator.

    This is version 0's layout, and it stays fixed: a random quantity added to the start since
    draws from its own stream of the episode's key (``noise.start_uniforms(keys, name,
    count)``), so that adding one leaves every other seeded start as it was.
    """
    return 3 * cfg.n_pursuers + 3


def draw_initial_state(
    cfg: HuntingConfig, generators: Sequence[np.random.Generator], indices: np.ndarray
) -> HuntingState:
    """The starting state of new episodes in the slots ``indices``, each drawn from its slot's
    generator: :func:`draws_per_episode` uniforms, then the key of its noise."""
    count = draws_per_episode(cfg)
    uniforms = np.empty((len(indices), count))
    keys = np.empty(len(indices), dtype=np.uint64)
    for row, slot in enumerate(indices):
        rng = generators[slot]
        uniforms[row] = rng.random(count)
        keys[row] = rng.integers(0, np.iinfo(np.uint64).max, dtype=np.uint64, endpoint=True)
    return initial_state(cfg, uniforms, keys)


def initial_state(cfg: HuntingConfig, uniforms: np.ndarray, keys: np.ndarray) -> HuntingState:
    """The starting state of ``B`` episodes from ``uniforms (B, draws_per_episode(cfg))`` in
    ``[0, 1)`` and noise keys ``(B,)`` uint64.

    Random starts put the prey at the origin with a uniform heading, and each pursuer at a
    uniform bearing and a distance uniform in ``[start_distance_min, start_distance_max]``
    from it, with a uniform heading and the lowest admissible speed (0 by default).
    """
    n = cfg.n_pursuers
    batch = uniforms.shape[0]
    u_distance, u_bearing, u_heading = (uniforms[:, k * n : (k + 1) * n] for k in range(3))
    u_prey_heading, u_mode, u_turn = (
        uniforms[:, 3 * n],
        uniforms[:, 3 * n + 1],
        uniforms[:, 3 * n + 2],
    )

    bodies = np.zeros((batch, n + 1, STATE_DIM))
    if cfg.initial_prey is not None:
        bodies[:, n, :3] = cfg.initial_prey
    else:
        bodies[:, n, THETA] = np.pi * (2.0 * u_prey_heading - 1.0)
    # each pursuer's lowest admissible speed (cfg.body_limits); the prey's is prey_speed
    lowest = np.clip(0.0, cfg.body_limits[:, 2], cfg.body_limits[:, 3])
    bodies[:, n, V] = cfg.prey_speed
    if cfg.start == "fixed":
        bodies[:, :n] = np.asarray(cfg.initial_pursuers, dtype=np.float64)
    else:
        span = cfg.start_distance_max - cfg.start_distance_min
        distance = cfg.start_distance_min + span * u_distance
        bearing = np.pi * (2.0 * u_bearing - 1.0)
        bodies[:, :n, X] = bodies[:, n, None, X] + distance * np.cos(bearing)
        bodies[:, :n, Y] = bodies[:, n, None, Y] + distance * np.sin(bearing)
        bodies[:, :n, THETA] = np.pi * (2.0 * u_heading - 1.0)
        bodies[:, :n, V] = lowest[:n]

    names = prey_law.prey_behaviour_names()
    if cfg.prey_mode == prey_law.AGENT:
        prey_mode = np.full(batch, prey_law.AGENT_CODE, dtype=np.int64)
    elif cfg.prey_mode == "mixed":
        count = len(names)  # one of the registered behaviours, uniformly
        prey_mode = np.minimum((u_mode * count).astype(np.int64), count - 1)
    else:
        prey_mode = np.full(batch, names.index(cfg.prey_mode), dtype=np.int64)

    rel = relative_kinematics(bodies[:, :n], bodies[:, n])
    slots = assign_slots(rel.beta, n, cfg.slot_offset, cfg.slot_assignment)
    zeros = np.zeros(batch, dtype=np.int64)
    return HuntingState(
        bodies=bodies,
        controls=np.zeros((batch, n + 1, 2)),
        slots=slots,
        prey_mode=prey_mode,
        prey_random_turn=cfg.prey_turn_rate * (2.0 * u_turn - 1.0),
        noise_key=np.asarray(keys, dtype=np.uint64).reshape(batch),
        step=zeros,
        hold_steps=zeros.copy(),
        obstacles=place_obstacles(cfg, bodies, keys),
        contacts=np.zeros((batch, n), dtype=bool),
    )


def measure(state: HuntingState, cfg: HuntingConfig) -> Measurement:
    """Relative kinematics and formation errors of every pursuer."""
    rel = relative_kinematics(state.pursuers, state.prey)
    err_r, err_beta = formation_errors(rel, state.slots, cfg.r0)
    return Measurement(rel, err_r, err_beta)


def capture_condition(meas: Measurement, cfg: HuntingConfig) -> np.ndarray:
    """``(B,)``: every pursuer within ``capture_tol_r`` of ``r0`` and ``capture_tol_beta`` of
    its slot."""
    inside = (np.abs(meas.err_r) <= cfg.capture_tol_r) & (
        np.abs(meas.err_beta) <= cfg.capture_tol_beta
    )
    return inside.all(axis=-1)


@njit
def in_tolerance_one(err_r, err_beta, tol_r, tol_beta):
    """:func:`capture_condition`'s test for one pursuer: the team is in the condition when
    every pursuer is."""
    return abs(err_r) <= tol_r and abs(err_beta) <= tol_beta


def is_captured(state: HuntingState, cfg: HuntingConfig) -> np.ndarray:
    """``(B,)``: the capture condition has held for ``capture_hold_time`` seconds."""
    return state.hold_steps >= cfg.capture_hold_steps


def is_newly_captured(state: HuntingState, cfg: HuntingConfig) -> np.ndarray:
    """``(B,)``: the hold time was completed at this step (the step the capture bonus is paid)."""
    return state.hold_steps == cfg.capture_hold_steps


def episode_end(
    captured: np.ndarray, step: np.ndarray, cfg: HuntingConfig
) -> tuple[np.ndarray, np.ndarray]:
    """``(terminated, truncated)``, each ``(B,)``: capture ends an episode when
    ``terminate_on_capture``, and ``max_cycles`` steps truncate one that has not ended."""
    out_of_time = step >= cfg.max_cycles
    if cfg.terminate_on_capture:
        return captured.copy(), out_of_time & ~captured
    return np.zeros_like(captured), out_of_time


@njit
def episode_end_one(captured, step, max_cycles, terminate_on_capture):
    """:func:`episode_end` for one episode."""
    if terminate_on_capture:
        return captured, step >= max_cycles and not captured
    return False, step >= max_cycles


def episode_time(step: np.ndarray, dt: float) -> np.ndarray:
    """Simulated seconds ``step * dt``, rounded to 1e-9 s so that 254 steps of 0.1 s read
    25.4, not 25.400000000000002 (``np.round(t, 9)``, written as the ``rint`` it is)."""
    return np.rint(step * dt * 1e9) / 1e9


@njit
def episode_time_one(step, dt):
    """:func:`episode_time` for one episode."""
    return np.rint(step * dt * 1e9) / 1e9


def prey_turns(state: HuntingState, cfg: HuntingConfig, prey_actions: np.ndarray | None):
    """``(modes, agent_turn, random_turn)`` of a step: the behaviour codes in the batch, the
    agent preys' turn rates (``None`` without one) and the random-turn process after the step.

    Each episode's behaviour code, drawn at reset, decides how its prey steers: a change of
    ``prey_mode`` reaches an episode at its next reset, on both backends."""
    modes = prey_law.modes_in(state.prey_mode)
    agent_turn = None
    if prey_law.AGENT_CODE in modes:
        if prey_actions is None:
            raise ValueError("the prey is an agent (prey_mode='agent'): prey_actions are needed")
        agent_turn = np.clip(prey_actions[:, 1], -1.0, 1.0) * cfg.prey_omega_max
    random_turn = state.prey_random_turn
    turning_codes = [code for code in prey_law.random_turn_codes() if code in modes]
    if turning_codes:
        redrawn = prey_law.update_random_turn(
            random_turn,
            counter_uniform(state.noise_key, state.step, 0),
            counter_uniform(state.noise_key, state.step, 1),
            cfg.prey_turn_switch_probability,
            cfg.prey_turn_rate,
        )
        turning = np.isin(state.prey_mode, turning_codes)
        random_turn = np.where(turning, redrawn, random_turn)
    return modes, agent_turn, random_turn


def transition(
    state: HuntingState,
    actions: np.ndarray,
    cfg: HuntingConfig,
    prey_actions: np.ndarray | None = None,
) -> tuple[HuntingState, Measurement]:
    """Advance ``B`` episodes by one control period ``dt``.

    Args:
        state: the current state.
        actions: ``(B, n, 2)`` normalised pursuer actions; they are clipped to ``[-1, 1]`` and
            scaled to ``(a, omega) = (a_max u_0, omega_max u_1)``.
        cfg: the configuration.
        prey_actions: ``(B, 2)`` normalised ``(acceleration, turn rate)`` of the prey where it
            is an agent (``prey_mode="agent"``), clipped to ``[-1, 1]`` and scaled by
            ``prey_a_max`` and ``prey_omega_max``, held over the control period like the
            pursuers' actions; the acceleration is read only with
            ``prey_action="turn_and_speed"``; ignored where the prey is scripted.

    Returns:
        The new state and its measurement (used for observation, reward and capture).
    """
    n = cfg.n_pursuers
    # float64 before scaling: float32 actions times a Python float stay float32 (NEP 50)
    clipped = np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0)
    accel = np.zeros(state.bodies.shape[:2])
    omega = np.zeros(state.bodies.shape[:2])
    limits = cfg.body_limits
    accel[:, :n] = clipped[..., 0] * limits[:n, 0]
    omega[:, :n] = clipped[..., 1] * limits[:n, 1]

    modes, agent_turn, random_turn = prey_turns(state, cfg, prey_actions)
    if agent_turn is not None and cfg.prey_controls_speed:
        agent = state.prey_mode == prey_law.AGENT_CODE
        prey_accel = np.clip(prey_actions[:, 0], -1.0, 1.0) * limits[n, 0]
        accel[:, n] = np.where(agent, prey_accel, 0.0)

    v_min, v_max = limits[:, 2], limits[:, 3]
    h = cfg.dt / cfg.substeps
    bodies = state.bodies
    accel_sum = np.zeros_like(accel)
    omega_sum = np.zeros_like(omega)
    contacts = np.zeros(state.contacts.shape, dtype=bool)
    avoids = threat_count(cfg, state.obstacles.shape[1]) > 0
    for _ in range(cfg.substeps):
        # The prey steers continuously: eq. 26 is re-evaluated every substep; obstacles and
        # walls near it count as threats (world.threat_points).
        threats = bodies[:, :n]
        if avoids:
            threats = np.concatenate([threats, threat_points(bodies, state.obstacles, cfg)], 1)
        omega[:, n] = prey_law.prey_turn_rate(
            threats,
            bodies[:, n],
            state.prey_mode,
            random_turn,
            cfg.prey_k_omega,
            cfg.prey_omega_max,
            modes,
            agent_turn,
        )
        bodies, accel_effective = integrate_unicycle(bodies, accel, omega, h, v_min, v_max)
        if cfg.has_world:
            bodies, touched = resolve_contacts(bodies, state.obstacles, cfg)
            contacts |= touched
        accel_sum += accel_effective
        omega_sum += omega
    controls = np.stack([accel_sum, omega_sum], axis=-1) / cfg.substeps

    provisional = state._replace(
        bodies=bodies, controls=controls, prey_random_turn=random_turn, contacts=contacts
    )
    meas = measure(provisional, cfg)
    hold_steps = np.where(capture_condition(meas, cfg), state.hold_steps + 1, 0)
    return provisional._replace(step=state.step + 1, hold_steps=hold_steps), meas


__all__ = [
    "HuntingState",
    "Measurement",
    "capture_condition",
    "draws_per_episode",
    "episode_end",
    "episode_time",
    "initial_state",
    "is_captured",
    "is_newly_captured",
    "measure",
    "transition",
]
