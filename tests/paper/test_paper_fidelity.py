"""The paper's cases against an independent simulation written from the equations alone.

The simulation below uses nothing of the package: the unicycles of eqs. 4–7 integrated by a
fine-step RK4 of the whole state, the relative kinematics of eqs. 2–3, the cooperative law of
eq. 23 computed from the true state (not from observations) with the paper's slots
``phi_i = 2 pi (i - 1) / n`` by pursuer index, and the prey of section IV (straight, or eq. 26
with its turn bound). Every control, the prey's turn rate too, is held over the control period;
the bounded variant adds the environment's saturation of ``a`` and ``omega`` and its speed
range (docs/model.md). The environment must agree with it to far below a millimetre; the
nearest slot assignment, which the paper does not use, must not.
"""

import math

import numpy as np
import pytest

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines.lyapunov import CooperativeLyapunovPolicy
from hunting_env.paper.episodes import record_episode

LAMBDA1, LAMBDA2, LAMBDA3 = np.array([0.1, 0.13]), np.array([0.5, 1.0]), np.array([0.003, 0.001])
PURSUERS = [(-30.0, 40.0, 0.0, 0.0), (0.0, 50.0, 0.0, 0.0), (50.0, 0.0, math.pi, 0.0)]
PREY = (0.0, 0.0, math.pi / 3, 10.0)
R0, V_EPS, DT = 10.0, 0.5, 0.01


def _wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _cooperative_law(bodies):
    """Eq. 23 for every pursuer from the true state; ``bodies`` rows ``(x, y, theta, v)``."""
    *pursuers, (xp, yp, thp, vp) = bodies
    n = len(pursuers)
    terms = []
    for i, (x, y, th, v) in enumerate(pursuers):
        r = math.hypot(xp - x, yp - y)
        beta = math.atan2(yp - y, xp - x)
        r_dot = vp * math.cos(thp - beta) - v * math.cos(th - beta)
        beta_dot = (vp * math.sin(thp - beta) - v * math.sin(th - beta)) / r
        e1 = np.array([r - R0, _wrap(beta - 2 * math.pi * i / n)])
        terms.append((r, r_dot, beta_dot, th - beta, v, e1))
    team = sum(t[-1] for t in terms)
    controls = []
    for r, r_dot, beta_dot, alpha, v, e1 in terms:
        v_reg = math.copysign(max(abs(v), V_EPS), v if v != 0 else 1.0)
        f = np.array([r * beta_dot**2, -2 * r_dot * beta_dot / r])
        b_inv = np.array(
            [
                [-math.cos(alpha), -r * math.sin(alpha)],
                [math.sin(alpha) / v_reg, -r * math.cos(alpha) / v_reg],
            ]
        )
        desired = -LAMBDA1 * e1 - LAMBDA2 * np.array([r_dot, beta_dot]) - LAMBDA3 * team
        controls.append(b_inv @ (desired - f))
    return np.array(controls)


def _prey_turn(bodies, reactive, omega_max):
    """Section IV: straight, or eq. 26 with ``K_omega = 1`` and ``|omega_p| <= omega_max``."""
    if not reactive:
        return 0.0
    away = sum(
        (bodies[-1, :2] - p[:2]) / np.sum((bodies[-1, :2] - p[:2]) ** 2) for p in bodies[:-1]
    )
    turn = _wrap(math.atan2(away[1], away[0]) - bodies[-1, 2])
    return float(np.clip(turn, -omega_max, omega_max))


def _rk4(bodies, accel, turn, duration, substeps):
    """Integrate ``(x, y, theta, v)`` rows with ``accel``, ``turn`` held for ``duration``."""
    h = duration / substeps

    def rate(s):
        return np.stack([s[:, 3] * np.cos(s[:, 2]), s[:, 3] * np.sin(s[:, 2]), turn, accel], 1)

    for _ in range(substeps):
        k1 = rate(bodies)
        k2 = rate(bodies + 0.5 * h * k1)
        k3 = rate(bodies + 0.5 * h * k2)
        k4 = rate(bodies + h * k3)
        bodies = bodies + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)
    return bodies


def independent_paper_run(reactive, bounded, steps, substeps=5):
    """Positions ``(steps + 1, 4, 2)``, the prey last, of the paper's case A or B."""
    bodies = np.array([*PURSUERS, PREY])
    a_max, omega_max, v_min, v_max, prey_omega_max = (
        (10.0, 3.0, 0.0, 20.0, 1.0) if bounded else (np.inf, np.inf, -np.inf, np.inf, np.inf)
    )
    path = [bodies[:, :2].copy()]
    for _ in range(steps):
        u = _cooperative_law(bodies)
        accel = np.append(np.clip(u[:, 0], -a_max, a_max), 0.0)
        # Every turn rate is held over the control period, the prey's too (``substeps=1``).
        turn = np.append(np.clip(u[:, 1], -omega_max, omega_max), 0.0)
        turn[-1] = _prey_turn(bodies, reactive, prey_omega_max)
        # A speed that reaches a limit stays there: split the period where one does, so that
        # the speed is smooth on every piece that RK4 integrates.
        with np.errstate(divide="ignore", invalid="ignore"):
            to_limit = (np.where(accel > 0, v_max, v_min) - bodies[:, 3]) / accel
        cuts = sorted({0.0, DT, *to_limit[(to_limit > 0) & (to_limit < DT)]})
        start_speed = bodies[:, 3].copy()
        for t0, t1 in zip(cuts, cuts[1:]):
            free = start_speed + accel * 0.5 * (t0 + t1)  # the unlimited speed mid-piece
            moving = accel * ((free > v_min) & (free < v_max))
            moving[-1] = 0.0
            pieces = max(1, round(substeps * (t1 - t0) / DT))
            bodies = _rk4(bodies, moving, turn, t1 - t0, pieces)
            bodies[:-1, 3] = np.clip(bodies[:-1, 3], v_min, v_max)
        path.append(bodies[:, :2].copy())
    return np.array(path)


def _environment_run(case, steps, **changes):
    make = HuntingConfig.paper_case_a if case == "A" else HuntingConfig.paper_case_b
    cfg = make(dt=DT, max_cycles=steps, terminate_on_capture=False, **changes)
    return record_episode(cfg, CooperativeLyapunovPolicy(cfg))


@pytest.mark.parametrize("bounded", [True, False], ids=["bounded", "unbounded"])
def test_case_a_matches_an_independent_simulation_with_the_papers_slots(bounded):
    steps = 3000  # 30 s: the whole approach and the capture
    reference = independent_paper_run(reactive=False, bounded=bounded, steps=steps)
    record = _environment_run("A", steps, unbounded=not bounded)
    assert np.abs(record.positions - reference).max() < 1e-6
    nearest = _environment_run("A", steps, unbounded=not bounded, slot_assignment="nearest")
    assert np.abs(nearest.positions - reference).max() > 5.0  # another slot order: metres apart


def test_case_b_matches_an_independent_simulation_with_the_papers_slots():
    steps = 1500  # 15 s of the reactive prey of eq. 26
    reference = independent_paper_run(reactive=True, bounded=True, steps=steps)
    record = _environment_run("B", steps)
    # A pursuer stops at v_min = 0 at t = 1.93 s; the environment's step puts Simpson's rule
    # on the clipped speed there (docs/model.md, "Integration"), a few micrometres off.
    assert np.abs(record.positions - reference).max() < 1e-4


@pytest.mark.parametrize("make", [HuntingConfig.paper_case_a, HuntingConfig.paper_case_b])
def test_paper_cases_put_pursuer_i_in_slot_i(make):
    for cfg, expected in (
        (make(), [0.0, 2 * math.pi / 3, 4 * math.pi / 3]),  # phi_i = 2 pi (i - 1) / n
        (make(slot_assignment="nearest"), [0.0, -2 * math.pi / 3, 2 * math.pi / 3]),
    ):
        sim = BatchedHunting(cfg, num_envs=1, seed=0)
        sim.reset()
        offsets = np.angle(np.exp(1j * (sim.state.slots[0] - np.array(expected))))
        assert np.abs(offsets).max() < 1e-12, (cfg.slot_assignment, sim.state.slots[0])


def test_case_a_with_the_papers_slots_is_captured_in_about_24_seconds():
    record = _environment_run("A", 3000)
    assert record.captured_at is not None and 20.0 < record.captured_at < 30.0
    nearest = _environment_run("A", 3000, slot_assignment="nearest")
    assert nearest.captured_at < 20.0  # the shorter travel of the nearest assignment


def test_unbounded_variant_never_saturates_the_papers_cases():
    for case in ("A", "B"):
        record = _environment_run(case, 3000, unbounded=True)
        assert not record.saturated.any()
        assert np.abs(record.accel).max() > 10.0  # beyond the default bound: the limits are off
