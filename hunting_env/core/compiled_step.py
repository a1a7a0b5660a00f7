"""The compiled (numba) step of the batched simulator: one loop over episodes and pursuers that
calls the scalar form of each part of the model.

``numpy_step.numpy_step`` (``sim.transition``, ``observation.observe``, ``reward.reward``) is
the reference, with the same signature. Each of the modules it composes keeps, beside its numpy
form, the scalar form this loop calls
(``dynamics.integrate_unicycle_one``, ``prey.prey_turn_rate_one``,
``relative.relative_kinematics_one``, ``sim.in_tolerance_one``, ``observation.observe_one``,
``reward.reward_one``, ...), so the model is written once per part; the loop only removes
numpy's per-call overhead (it dominates at small batches) and its temporaries (at large ones).
The configuration reaches the loop as one float array packed by name (:data:`PARAMS`), the
bodies' limits as the rows of ``HuntingConfig.body_limits``.
Needs the ``fast`` extra (numba); without it, ``BatchedHunting`` uses the numpy path.
"""

from __future__ import annotations

import types

import numpy as np

from hunting_env.config import HuntingConfig
from hunting_env.core.outputs import StepOutputs, StepParams
from hunting_env.model import prey
from hunting_env.model.compiled import AVAILABLE, field_positions, inlined, njit, pack
from hunting_env.model.dynamics import THETA, V, X, Y, clip_one, integrate_unicycle_one
from hunting_env.model.prey import AGENT_CODE, prey_turn_rate_one, random_turn_one
from hunting_env.model.relative import (
    formation_errors_one,
    line_of_sight_one,
    relative_kinematics_one,
)
from hunting_env.model.reward import REWARD_PARAMS, reward_one, reward_params, slot_distance_one
from hunting_env.model.reward import W as REWARD_FIELD
from hunting_env.model.sim import HuntingState, episode_end_one, episode_time_one, in_tolerance_one
from hunting_env.model.world import resolve_contacts_one, threat_count_one, threat_points_one
from hunting_env.observe.observation import observation_params, observe_one
from hunting_env.observe.world_observation import observe_world_one

PARAMS = (
    "dt",
    "substeps",
    "prey_k_omega",
    "prey_omega_max",
    "prey_turn_rate",
    "prey_turn_switch_probability",
    "r0",
    "capture_tol_r",
    "capture_tol_beta",
    "team_reward",
    "capture_hold_steps",
    "max_cycles",
    "terminate_on_capture",
    "has_world",
    "arena_half_width",
    "robot_radius",
    "prey_avoid_range",
    "obs_obstacles",
    "obstacle_sensing_range",
    "comm_code",
    "comm_radius",
    "prey_controls_speed",
)
"""The ``HuntingConfig`` fields and properties the loop itself reads, by name, in the order
:func:`kernel_params` packs them; the numpy step reads the same names as attributes. The
reward's and the observation's own parameters follow, as ``reward.REWARD_PARAMS`` and
``observation.OBSERVATION_PARAMS`` name them. The pursuers'
limits, one row per body, come as their own array (``HuntingConfig.body_limits``)."""

P = field_positions("KernelParam", PARAMS)
"""Where each of :data:`PARAMS` sits in the packed array: the kernel reads ``p[P.dt]``."""

REWARD_AT = len(PARAMS)
OBSERVATION_AT = REWARD_AT + len(REWARD_PARAMS)
"""Where the reward's and the observation's parameters start in the packed array."""


def kernel_params(cfg: HuntingConfig) -> np.ndarray:
    """The configuration as the float array the kernel reads: :data:`PARAMS`, then
    ``reward.reward_params`` and ``observation.observation_params``."""
    return np.concatenate([pack(cfg, PARAMS), reward_params(cfg), observation_params(cfg)])


@inlined
def move_bodies_one(
    b, bodies, controls, contacts, trig, actions, agent_turn, agent_accel, mode, turn, obstacles,
    limits, p, threat_view, push,
):  # fmt: skip
    """One control period of episode ``b``'s bodies ``bodies[b] (n + 1, 4)``, in place: the
    prey steers at the start of each substep, every body integrates its unicycle within its
    row of ``limits`` (``HuntingConfig.body_limits``), and the world's contacts are resolved;
    ``agent_accel`` is an agent prey's acceleration (0 for one that holds its speed).
    Writes the episode's mean effective controls and contacts, and ``cos, sin`` of each
    pursuer's heading into ``trig[2:4]``; returns those of the prey's. (Arrays are indexed by
    ``b`` here rather than sliced by the caller: a slice per episode costs the loop a tenth.)"""
    body = bodies[b]
    n = body.shape[0] - 1
    substeps = int(p[P.substeps])
    h = p[P.dt] / substeps
    half_width = p[P.arena_half_width]
    threats = threat_view.shape[0] - 1 - n
    cos_p, sin_p = 0.0, 0.0
    for k in range(n + 1):
        controls[b, k, 0] = 0.0
        controls[b, k, 1] = 0.0
    for i in range(n):
        contacts[b, i] = False
    for _ in range(substeps):
        # the prey steers from the positions at the start of the substep, with the obstacles
        # and walls near it as threats
        view = body
        if threats > 0:
            threat_points_one(threat_view, body, n, obstacles[b], half_width, p[P.prey_avoid_range])
            view = threat_view
        omega_p = prey_turn_rate_one(
            view, n + threats, mode, turn, agent_turn, p[P.prey_k_omega], p[P.prey_omega_max]
        )
        for i in range(n + 1):
            if i < n:
                a = clip_one(actions[b, i, 0], -1.0, 1.0) * limits[i, 0]
                w = clip_one(actions[b, i, 1], -1.0, 1.0) * limits[i, 1]
            else:  # the prey turns by its law; it holds its speed unless it is an agent
                a, w = agent_accel, omega_p  # with prey_action="turn_and_speed"
            x, y, th, v, a_eff, cos_t, sin_t = integrate_unicycle_one(
                body[i, X], body[i, Y], body[i, THETA], body[i, V], a, w, h,
                limits[i, 2], limits[i, 3],
            )  # fmt: skip
            body[i, X], body[i, Y], body[i, THETA], body[i, V] = x, y, th, v
            controls[b, i, 0] += a_eff
            controls[b, i, 1] += w
            if i < n:
                trig[2, i], trig[3, i] = cos_t, sin_t
            else:
                cos_p, sin_p = cos_t, sin_t
        if p[P.has_world] > 0.5:
            resolve_contacts_one(
                body, n, obstacles[b], half_width, p[P.robot_radius], contacts[b], push
            )
    for k in range(n + 1):
        controls[b, k, 0] /= substeps
        controls[b, k, 1] /= substeps
    return cos_p, sin_p


@inlined
def measure_one(b, body, cos_p, sin_p, slots, trig, rel, err, p):
    """Eqs. 2-3 and the formation errors of episode ``b``'s pursuers after a move, into
    ``rel[b]``, ``err[:, b]`` and ``trig[0:2]`` (``cos, sin`` of ``theta_i - beta_i``);
    returns whether every pursuer is within the capture tolerances."""
    n = body.shape[0] - 1
    inside = True
    for i in range(n):
        r, beta, r_dot, tangential, beta_dot, alpha, cos_a, sin_a = relative_kinematics_one(
            body[n, X], body[n, Y], cos_p, sin_p, body[n, V],
            body[i, X], body[i, Y], body[i, THETA], body[i, V], trig[2, i], trig[3, i],
        )  # fmt: skip
        rel[b, 0, i], rel[b, 1, i], rel[b, 2, i] = r, beta, r_dot
        rel[b, 3, i], rel[b, 4, i], rel[b, 5, i] = tangential, beta_dot, alpha
        trig[0, i], trig[1, i] = cos_a, sin_a
        err[0, b, i], err[1, b, i] = formation_errors_one(r, beta, slots[b, i], p[P.r0])
        if not in_tolerance_one(
            err[0, b, i], err[1, b, i], p[P.capture_tol_r], p[P.capture_tol_beta]
        ):
            inside = False
    return inside


@inlined
def errors_before_one(b, bodies, slots, previous, r0):
    """Each pursuer's distance from its slot (``reward.slot_distance``) in episode ``b``'s
    state before the step, into ``previous (n,)``: reward version 2 pays its decrease."""
    n = bodies.shape[1] - 1
    for i in range(n):
        _, _, r, beta = line_of_sight_one(
            bodies[b, n, X], bodies[b, n, Y], bodies[b, i, X], bodies[b, i, Y]
        )
        err_r, err_beta = formation_errors_one(r, beta, slots[b, i], r0)
        previous[i] = slot_distance_one(err_r, err_beta, r0)


@inlined
def reward_episode_one(b, rewards, err, actions, completed, contacts, weights, team, previous):
    """The rewards ``rewards[b] (n,)`` of episode ``b``'s pursuers (``reward.reward_one`` each,
    their mean for a ``team`` reward); returns the team's mean formation error."""
    n = rewards.shape[1]
    mean = 0.0
    error_sum = 0.0
    for i in range(n):
        u0 = clip_one(actions[b, i, 0], -1.0, 1.0)
        u1 = clip_one(actions[b, i, 1], -1.0, 1.0)
        value, error = reward_one(
            err[0, b, i], err[1, b, i], u0, u1, completed, contacts[b, i], weights, previous[i]
        )
        rewards[b, i] = value
        error_sum += error
        mean += value
    if team:
        for i in range(n):
            rewards[b, i] = mean / n
    return error_sum / n


@njit
def step_kernel(
    bodies, slots, prey_mode, random_turn, noise_key, steps, hold_steps, first_capture,
    obstacles, limits, actions, prey_actions, p, low, high, outputs,
):  # fmt: skip
    """One control period of every episode, written into ``outputs``, the arrays of a
    :class:`StepOutputs` as a plain tuple (numba reads a plain tuple faster);
    ``first_capture (B,)``, the step of each episode's first capture (-1 before it), is updated
    in place. ``prey_actions (B, 2)`` are the normalised ``(acceleration, turn rate)`` of
    agent preys (read only where ``prey_mode`` is ``prey.AGENT_CODE``, the acceleration only
    with ``prey_action="turn_and_speed"``). ``obstacles (B, K, 3)`` are the episodes'
    obstacles, ``limits (n + 1, 4)`` every body's ``(a_max, omega_max, v_min, v_max)``
    (``HuntingConfig.body_limits``). ``p`` is :func:`kernel_params`; ``low``, ``high`` the
    version-0 observation bounds."""
    out = StepOutputs(*outputs)
    n = bodies.shape[1] - 1
    new_bodies, rel, err = out.bodies, out.rel, out.err
    trig = np.empty((4, n))  # cos, sin of theta_i - beta_i; cos, sin of theta_i
    weights = p[REWARD_AT:OBSERVATION_AT]
    scales = p[OBSERVATION_AT:]
    half_width = p[P.arena_half_width]
    threats = threat_count_one(obstacles.shape[1], half_width, p[P.prey_avoid_range])
    threat_view = np.empty((n + threats + 1, 4))
    push = np.empty((n, 2))
    seen, graph = int(p[P.obs_obstacles]), int(p[P.comm_code])
    nearest = np.empty((2, max(seen, 1)))
    team = p[P.team_reward] > 0.5
    shaped = weights[REWARD_FIELD.reward_version] > 1.5  # version 2 reads the errors before
    previous = np.zeros(n)
    for b in range(bodies.shape[0]):
        out.step[b] = steps[b] + 1
        mode = prey_mode[b]
        turn = random_turn_one(
            random_turn[b], mode, noise_key[b], steps[b],
            p[P.prey_turn_switch_probability], p[P.prey_turn_rate],
        )  # fmt: skip
        out.random_turn[b] = turn
        agent_turn = clip_one(prey_actions[b, 1], -1.0, 1.0) * p[P.prey_omega_max]
        agent_accel = 0.0
        if mode == AGENT_CODE and p[P.prey_controls_speed] > 0.5:
            agent_accel = clip_one(prey_actions[b, 0], -1.0, 1.0) * limits[n, 0]
        new_bodies[b] = bodies[b]  # copied while the episode is in cache
        cos_p, sin_p = move_bodies_one(
            b, new_bodies, out.controls, out.contacts, trig, actions, agent_turn, agent_accel,
            mode, turn, obstacles, limits, p, threat_view, push,
        )  # fmt: skip
        body = new_bodies[b]
        inside = measure_one(b, body, cos_p, sin_p, slots, trig, rel, err, p)
        out.hold_steps[b] = hold_steps[b] + 1 if inside else 0
        out.captured[b] = out.hold_steps[b] >= p[P.capture_hold_steps]
        if out.captured[b] and first_capture[b] < 0:
            first_capture[b] = out.step[b]
        out.success[b] = first_capture[b] >= 0
        out.time[b] = episode_time_one(out.step[b], p[P.dt])
        out.terminated[b], out.truncated[b] = episode_end_one(
            out.captured[b], out.step[b], p[P.max_cycles], p[P.terminate_on_capture] > 0.5
        )
        observe_one(
            out.obs[b], rel[b], trig, err[1, b], body[:n, V], n, scales, low, high,
            graph, p[P.comm_radius], body,
        )  # fmt: skip
        if out.world.shape[2] > 0:
            observe_world_one(
                out.world[b], body, n, obstacles[b], seen, half_width,
                p[P.obstacle_sensing_range], nearest, trig[2], trig[3],
            )  # fmt: skip
        completed = out.hold_steps[b] == p[P.capture_hold_steps]
        if shaped:
            errors_before_one(b, bodies, slots, previous, p[P.r0])
        out.formation_error[b] = reward_episode_one(
            b, out.rewards, err, actions, completed, out.contacts, weights, team, previous
        )


_built: dict[int, object] = {}


def step_kernel_for_registry():
    """The compiled step for the prey behaviours registered now (``prey.prey_behaviours``).

    For the built-in behaviours it is :func:`step_kernel`, cached on disk. After
    ``prey.register_prey_behaviour`` it is the same function compiled again, with the prey's
    scalar laws built for the new registry in place of the built-in ones: the loop is written
    once, and the registry's laws are compiled into it (numba calls a function it knows when it
    compiles, not one looked up at run time).
    """
    version = prey.registry_version()
    kernel = _built.get(version)
    if kernel is None:
        behaviours = prey.prey_behaviours()
        if behaviours == prey.BUILT_IN:
            kernel = step_kernel
        else:
            turn_rate_one, turn_one = prey.compile_prey_laws(behaviours)
            move = _recompiled(move_bodies_one, prey_turn_rate_one=turn_rate_one)
            kernel = _recompiled(step_kernel, random_turn_one=turn_one, move_bodies_one=move)
        _built.clear()
        _built[version] = kernel
    return kernel


def _recompiled(function, **names):
    """``function`` compiled again with ``names`` bound to other compiled functions (not
    cached on disk: the registry is this process's own)."""
    loop = function.py_func
    scope = {**loop.__globals__, **names}
    inline = function.targetoptions.get("inline") == "always"
    return njit(types.FunctionType(loop.__code__, scope, loop.__name__), cache=False, inline=inline)


def compiled_step(
    state: HuntingState,
    first_capture: np.ndarray,
    actions: np.ndarray,
    prey_actions: np.ndarray,
    params: StepParams,
    outputs: StepOutputs | None = None,
) -> tuple[HuntingState, StepOutputs]:
    """One step of every episode of ``state`` through :func:`step_kernel_for_registry`: the
    new state and the step's outputs (``first_capture`` is updated in place), as
    ``numpy_step.numpy_step`` computes them. ``outputs``: arrays of an earlier step to write
    into instead of fresh ones (``BatchedHunting``'s ``reuse_outputs``)."""
    batch, n = len(state.step), state.bodies.shape[1] - 1
    out = outputs
    if out is None or out.bodies.shape[0] != batch or out.world.shape[2] != params.sensed:
        out = StepOutputs.allocate(batch, n, params.sensed)
    step_kernel_for_registry()(
        state.bodies,
        state.slots,
        state.prey_mode,
        state.prey_random_turn,
        state.noise_key,
        state.step,
        state.hold_steps,
        first_capture,
        state.obstacles,
        params.limits,
        np.ascontiguousarray(actions, dtype=np.float64),
        prey_actions,
        params.packed,
        params.low,
        params.high,
        tuple(out),
    )
    new_state = HuntingState(  # not _replace: this runs every step
        out.bodies,
        out.controls,
        state.slots,
        state.prey_mode,
        out.random_turn,
        state.noise_key,
        out.step,
        out.hold_steps,
        state.obstacles,
        out.contacts,
    )
    return new_state, out


if not AVAILABLE:
    step_kernel = None  # noqa: F811  (BatchedHunting then takes the numpy path)
