"""A compiled (numba) step of the batched simulator, behind the same state and results.

``sim.transition`` + ``observation.observe`` + ``reward.reward`` in numpy are the reference; this
module computes the same quantities in one loop over episodes and pursuers, which removes
numpy's per-call overhead (it dominates at small batches) and its temporaries (at large ones).
The tests check that both paths agree to float tolerance over random states and configurations.
Needs the ``fast`` extra (numba); without it, ``BatchedHunting`` uses the numpy path.
"""

from __future__ import annotations

import math

import numpy as np

try:
    import numba
except ImportError:  # the numpy path is used
    numba = None

from hunting_env.config import HuntingConfig
from hunting_env.observation import OBS_DIM
from hunting_env.prey import RANDOM, REACTIVE, REACTIVE_NOISY
from hunting_env.relative import R_EPS
from hunting_env.reward import ERROR_CLIP

AVAILABLE = numba is not None

# Float parameters, in the order of kernel_params().
(
    P_DT,
    P_SUBSTEPS,
    P_A_MAX,
    P_OMEGA_MAX,
    P_V_MIN,
    P_V_MAX,
    P_PREY_SPEED,
    P_K_OMEGA,
    P_PREY_OMEGA_MAX,
    P_TURN_RATE,
    P_SWITCH_P,
    P_R0,
    P_TOL_R,
    P_TOL_BETA,
    P_OBS_CLIP,
    P_SPEED_SCALE,
    P_V_SCALE,
    P_W_ERR,
    P_W_PREC,
    P_W_CTRL,
    P_BONUS,
    P_TEAM,
    P_HOLD,
) = range(23)


def kernel_params(cfg: HuntingConfig) -> np.ndarray:
    """The configuration as the float array the kernel reads."""
    return np.array(
        [
            cfg.dt,
            cfg.substeps,
            cfg.a_max,
            cfg.omega_max,
            cfg.v_min,
            cfg.v_max,
            cfg.prey_speed,
            cfg.prey_k_omega,
            cfg.prey_omega_max,
            cfg.prey_turn_rate,
            cfg.prey_turn_switch_probability,
            cfg.r0,
            cfg.capture_tol_r,
            cfg.capture_tol_beta,
            cfg.obs_distance_clip,
            cfg.speed_scale,
            max(abs(cfg.v_min), cfg.v_max),
            cfg.reward_error_weight,
            cfg.reward_precision_weight,
            cfg.reward_control_weight,
            cfg.capture_bonus,
            float(cfg.reward_sharing == "team"),
            cfg.capture_hold_steps,
        ]
    )


if AVAILABLE:
    njit = numba.njit(cache=True, fastmath=False, nogil=True)
else:  # the functions stay plain Python and are never called

    def njit(function):
        return function


_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)
_STREAM = np.uint64(0xD1B54A32D192ED03)
_S30, _S27, _S31, _S11 = np.uint64(30), np.uint64(27), np.uint64(31), np.uint64(11)
_ONE = np.uint64(1)
_TO_UNIT = 1.0 / float(1 << 53)
_PI = math.pi
_TWO_PI = 2.0 * math.pi


@njit
def wrap(angle):
    return _PI - np.remainder(_PI - angle, _TWO_PI)


@njit
def counter_uniform(key, counter, stream):
    z = key + (np.uint64(counter) + _ONE) * _GOLDEN + np.uint64(stream) * _STREAM
    z = (z ^ (z >> _S30)) * _MIX1
    z = (z ^ (z >> _S27)) * _MIX2
    z = z ^ (z >> _S31)
    return float(z >> _S11) * _TO_UNIT


@njit
def clip(x, lo, hi):
    return lo if x < lo else (hi if x > hi else x)


@njit
def integrate(x, y, theta, v, a, w, h, lo, hi):
    # RK4 = Simpson's rule on the exact v(t), theta(t) (see dynamics.py); the headings at
    # h/2 and h come from angle-sum identities, so that only two sines and cosines are taken.
    cos0, sin0 = math.cos(theta), math.sin(theta)
    half = 0.5 * h * w
    cos_d, sin_d = math.cos(half), math.sin(half)
    cos_mid = cos0 * cos_d - sin0 * sin_d
    sin_mid = sin0 * cos_d + cos0 * sin_d
    cos_end = cos_mid * cos_d - sin_mid * sin_d
    sin_end = sin_mid * cos_d + cos_mid * sin_d
    v_mid = clip(v + 0.5 * h * a, lo, hi)
    v_end = clip(v + h * a, lo, hi)
    dx = (h / 6.0) * (v * cos0 + 4.0 * v_mid * cos_mid + v_end * cos_end)
    dy = (h / 6.0) * (v * sin0 + 4.0 * v_mid * sin_mid + v_end * sin_end)
    return x + dx, y + dy, wrap(theta + h * w), v_end, (v_end - v) / h, cos_end, sin_end


@njit
def step_kernel(bodies, slots, prey_mode, random_turn, noise_key, steps, hold_steps, actions, p):
    """One control period of every episode: returns new bodies, controls, random turn, steps and
    hold steps; relative kinematics ``(6, B, n)`` and errors ``(2, B, n)``; observations,
    rewards, captures and each pursuer's formation error (``reward.formation_error``).
    ``p`` is :func:`kernel_params`."""
    batch, bodies_n = bodies.shape[0], bodies.shape[1]
    n = bodies_n - 1
    substeps = int(p[P_SUBSTEPS])
    h = p[P_DT] / substeps
    new_bodies = np.empty_like(bodies)
    controls = np.zeros((batch, bodies_n, 2))
    new_turn = np.empty(batch)
    new_steps = steps + 1
    new_hold = np.empty_like(hold_steps)
    rel = np.empty((6, batch, n))  # r, beta, r_dot, tangential, beta_dot, alpha
    err = np.empty((2, batch, n))
    obs = np.empty((batch, n, OBS_DIM), dtype=np.float32)
    rewards = np.empty((batch, n))
    shaping_error = np.empty((batch, n))
    captured = np.empty(batch, dtype=np.bool_)
    trig = np.empty((4, n))  # cos, sin of theta_i - beta_i; cos, sin of theta_i
    for b in range(batch):
        turn = random_turn[b]
        mode = prey_mode[b]
        if mode == REACTIVE_NOISY or mode == RANDOM:  # the episode's own behaviour decides
            u_event = counter_uniform(noise_key[b], steps[b], 0)
            u_value = counter_uniform(noise_key[b], steps[b], 1)
            if u_event < p[P_SWITCH_P]:
                turn = p[P_TURN_RATE] * (2.0 * u_value - 1.0)
        new_turn[b] = turn
        for k in range(bodies_n):
            for c in range(4):
                new_bodies[b, k, c] = bodies[b, k, c]
        for _ in range(substeps):
            px, py, ptheta = new_bodies[b, n, 0], new_bodies[b, n, 1], new_bodies[b, n, 2]
            omega_p = 0.0
            if mode == REACTIVE or mode == REACTIVE_NOISY:  # eq. 26
                sx = 0.0
                sy = 0.0
                for i in range(n):
                    dx = px - new_bodies[b, i, 0]
                    dy = py - new_bodies[b, i, 1]
                    weight = 1.0 / max(dx * dx + dy * dy, R_EPS * R_EPS)
                    sx += dx * weight
                    sy += dy * weight
                omega_p = p[P_K_OMEGA] * wrap(math.atan2(sy, sx) - ptheta)
            if mode == REACTIVE_NOISY or mode == RANDOM:
                omega_p = omega_p + turn
            omega_p = clip(omega_p, -p[P_PREY_OMEGA_MAX], p[P_PREY_OMEGA_MAX])
            for i in range(n):
                a = clip(actions[b, i, 0], -1.0, 1.0) * p[P_A_MAX]
                w = clip(actions[b, i, 1], -1.0, 1.0) * p[P_OMEGA_MAX]
                x, y, th, v, a_eff, trig[2, i], trig[3, i] = integrate(
                    new_bodies[b, i, 0],
                    new_bodies[b, i, 1],
                    new_bodies[b, i, 2],
                    new_bodies[b, i, 3],
                    a,
                    w,
                    h,
                    p[P_V_MIN],
                    p[P_V_MAX],
                )
                (
                    new_bodies[b, i, 0],
                    new_bodies[b, i, 1],
                    new_bodies[b, i, 2],
                    new_bodies[b, i, 3],
                ) = x, y, th, v
                controls[b, i, 0] += a_eff
                controls[b, i, 1] += w
            x, y, th, v, a_eff, cos_p, sin_p = integrate(
                px,
                py,
                ptheta,
                new_bodies[b, n, 3],
                0.0,
                omega_p,
                h,
                p[P_PREY_SPEED],
                p[P_PREY_SPEED],
            )
            new_bodies[b, n, 0], new_bodies[b, n, 1], new_bodies[b, n, 2], new_bodies[b, n, 3] = (
                x,
                y,
                th,
                v,
            )
            controls[b, n, 0] += a_eff
            controls[b, n, 1] += omega_p
        for k in range(bodies_n):
            controls[b, k, 0] /= substeps
            controls[b, k, 1] /= substeps

        # measurement (relative.py) and the capture condition (sim.py)
        px, py, ptheta, pv = (
            new_bodies[b, n, 0],
            new_bodies[b, n, 1],
            new_bodies[b, n, 2],
            new_bodies[b, n, 3],
        )
        inside = True
        # cos_p, sin_p (prey) and trig[2:] (pursuers): headings after the last substep
        for i in range(n):
            dx = px - new_bodies[b, i, 0]
            dy = py - new_bodies[b, i, 1]
            r = math.hypot(dx, dy)
            beta = math.atan2(dy, dx)
            # cos and sin of the line of sight from the offsets (atan2(0, 0) = 0 on top of the prey)
            cos_b, sin_b = (dx / r, dy / r) if r > 0.0 else (1.0, 0.0)
            theta, speed = new_bodies[b, i, 2], new_bodies[b, i, 3]
            cos_t, sin_t = trig[2, i], trig[3, i]
            cos_a, sin_a = cos_t * cos_b + sin_t * sin_b, sin_t * cos_b - cos_t * sin_b
            r_dot = pv * (cos_p * cos_b + sin_p * sin_b) - speed * cos_a
            tangential = pv * (sin_p * cos_b - cos_p * sin_b) - speed * sin_a
            rel[0, b, i], rel[1, b, i], rel[2, b, i] = r, beta, r_dot
            rel[3, b, i], rel[4, b, i] = tangential, tangential / max(r, R_EPS)
            rel[5, b, i] = wrap(theta - beta)
            trig[0, i], trig[1, i] = cos_a, sin_a
            err[0, b, i] = r - p[P_R0]
            err[1, b, i] = wrap(beta - slots[b, i])
            if abs(err[0, b, i]) > p[P_TOL_R] or abs(err[1, b, i]) > p[P_TOL_BETA]:
                inside = False
        new_hold[b] = hold_steps[b] + 1 if inside else 0
        captured[b] = new_hold[b] >= p[P_HOLD]

        # observation (observation.py)
        err_r_sum = 0.0
        err_beta_sum = 0.0
        for i in range(n):
            r = rel[0, b, i]
            e_r = min(r, p[P_OBS_CLIP] * p[P_R0]) / p[P_R0] - 1.0
            e_b = err[1, b, i] / _PI
            err_r_sum += e_r
            err_beta_sum += e_b
            obs[b, i, 0] = e_r
            obs[b, i, 1] = e_b
            obs[b, i, 2] = math.sin(err[1, b, i])
            obs[b, i, 3] = math.cos(err[1, b, i])
            obs[b, i, 4] = rel[2, b, i] / p[P_SPEED_SCALE]
            obs[b, i, 5] = rel[3, b, i] / p[P_SPEED_SCALE]
            obs[b, i, 6] = new_bodies[b, i, 3] / p[P_V_SCALE]
            obs[b, i, 7] = trig[1, i]
            obs[b, i, 8] = trig[0, i]
        high_r = p[P_OBS_CLIP] - 1.0
        for i in range(n):
            obs[b, i, 9] = err_r_sum / n
            obs[b, i, 10] = err_beta_sum / n
            obs[b, i, 11] = 1.0 / n
            for f in range(OBS_DIM):
                hi = high_r if (f == 0 or f == 9) else 1.0
                lo = 0.0 if f == 11 else -1.0
                obs[b, i, f] = min(max(obs[b, i, f], lo), hi)

        # reward (reward.py)
        mean = 0.0
        for i in range(n):
            e_r, e_b = err[0, b, i], err[1, b, i]
            shaping = min(abs(e_r) / p[P_R0], ERROR_CLIP) + abs(e_b) / _PI
            shaping_error[b, i] = shaping
            precision = math.exp(-0.5 * (e_r / p[P_TOL_R]) ** 2 - 0.5 * (e_b / p[P_TOL_BETA]) ** 2)
            u0 = clip(actions[b, i, 0], -1.0, 1.0)
            u1 = clip(actions[b, i, 1], -1.0, 1.0)
            value = (
                -p[P_W_ERR] * shaping
                + p[P_W_PREC] * precision
                - p[P_W_CTRL] * (u0 * u0 + u1 * u1)
                + (p[P_BONUS] if new_hold[b] == p[P_HOLD] else 0.0)
            )
            rewards[b, i] = value
            mean += value
        if p[P_TEAM] > 0.5:
            for i in range(n):
                rewards[b, i] = mean / n
    return (
        new_bodies,
        controls,
        new_turn,
        new_steps,
        new_hold,
        rel,
        err,
        obs,
        rewards,
        captured,
        shaping_error,
    )


if not AVAILABLE:
    step_kernel = None  # noqa: F811  (BatchedHunting then takes the numpy path)
