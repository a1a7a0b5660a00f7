"""The simulator's physics against closed forms and finite differences."""

import itertools

import numpy as np
import pytest

from hunting_env.model.dynamics import integrate_unicycle, wrap_angle
from hunting_env.model.formation import assign_slots, slot_angles
from hunting_env.model.relative import (
    dynamics_terms,
    formation_errors,
    input_matrix_inverse,
    prey_manoeuvre_terms,
    relative_kinematics,
)

WIDE = (-1e9, 1e9)


def run(body, accel, omega, h, steps, limits=WIDE):
    state = np.asarray(body, dtype=np.float64)
    for _ in range(steps):
        state, _ = integrate_unicycle(state, np.float64(accel), np.float64(omega), h, *limits)
    return state


def test_straight_run_is_exact():
    end = run([1.0, 2.0, 0.3, 5.0], 0.0, 0.0, 0.1, 100)
    assert end[:2] == pytest.approx([1.0 + 50 * np.cos(0.3), 2.0 + 50 * np.sin(0.3)], abs=1e-9)
    assert end[3] == 5.0


def test_constant_acceleration_is_exact():
    end = run([0.0, 0.0, 0.0, 1.0], 2.0, 0.0, 0.1, 30)
    t = 3.0
    assert end[0] == pytest.approx(1.0 * t + 0.5 * 2.0 * t**2, abs=1e-9)
    assert end[3] == pytest.approx(1.0 + 2.0 * t, abs=1e-12)


def test_constant_turn_traces_the_circle():
    v, omega, theta0, t = 5.0, 0.5, 0.2, 10.0
    end = run([0.0, 0.0, theta0, v], 0.0, omega, 0.1, 100)
    radius = v / omega
    expected = [
        radius * (np.sin(theta0 + omega * t) - np.sin(theta0)),
        -radius * (np.cos(theta0 + omega * t) - np.cos(theta0)),
    ]
    assert end[:2] == pytest.approx(expected, abs=1e-6)
    assert end[2] == pytest.approx(wrap_angle(theta0 + omega * t), abs=1e-12)


def test_speed_saturates_and_effective_acceleration_reports_it():
    state = np.array([0.0, 0.0, 0.0, 0.0])
    accelerations = []
    for _ in range(30):
        state, eff = integrate_unicycle(state, np.float64(10.0), np.float64(0.0), 0.1, 0.0, 20.0)
        accelerations.append(float(eff))
    assert state[3] == 20.0
    # 2 s of constant acceleration (20 m), then 1 s at 20 m/s.
    assert state[0] == pytest.approx(40.0, abs=1e-9)
    assert accelerations[0] == pytest.approx(10.0) and accelerations[-1] == 0.0


def test_headings_stay_wrapped():
    angles = np.linspace(-20, 20, 4001)
    wrapped = wrap_angle(angles)
    assert (wrapped > -np.pi).all() and (wrapped <= np.pi).all()
    assert np.allclose(np.cos(wrapped), np.cos(angles)) and np.allclose(
        np.sin(wrapped), np.sin(angles)
    )
    assert wrap_angle(np.array(-np.pi)) == np.pi


def _random_scene(rng, n=4):
    pursuers = np.column_stack(
        [
            rng.uniform(-50, 50, n),
            rng.uniform(-50, 50, n),
            rng.uniform(-np.pi, np.pi, n),
            rng.uniform(1, 15, n),
        ]
    )
    prey = np.array([rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-np.pi, np.pi), 10.0])
    return pursuers, prey


@pytest.mark.parametrize("seed", range(5))
def test_relative_rates_match_finite_differences(seed):
    """Eq. 3 against central differences of positions (straight motion is integrated exactly)."""
    rng = np.random.default_rng(seed)
    pursuers, prey = _random_scene(rng)
    h = 1e-4

    def at(t):
        p = integrate_unicycle(pursuers, np.zeros(4), np.zeros(4), t, *WIDE)[0]
        q = integrate_unicycle(prey, np.float64(0), np.float64(0), t, *WIDE)[0]
        return relative_kinematics(p, q)

    rel, ahead, behind = relative_kinematics(pursuers, prey), at(h), at(-h)
    assert rel.r_dot == pytest.approx((ahead.r - behind.r) / (2 * h), rel=1e-6, abs=1e-6)
    beta_rate = wrap_angle(ahead.beta - behind.beta) / (2 * h)
    assert rel.beta_dot == pytest.approx(beta_rate, rel=1e-6, abs=1e-6)
    assert rel.tangential == pytest.approx(rel.r * rel.beta_dot, rel=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_relative_dynamics_match_second_differences(seed):
    """Eq. 14, [r'', beta''] = f + B u, against second differences with a non-manoeuvring prey."""
    rng = np.random.default_rng(100 + seed)
    pursuers, prey = _random_scene(rng)
    accel, omega = rng.uniform(-5, 5, 4), rng.uniform(-1, 1, 4)
    h = 1e-3

    def at(t):
        p = integrate_unicycle(pursuers, accel, omega, t, *WIDE)[0]
        q = integrate_unicycle(prey, np.float64(0), np.float64(0), t, *WIDE)[0]
        return relative_kinematics(p, q)

    rel, ahead, behind = relative_kinematics(pursuers, prey), at(h), at(-h)
    r_dd = (ahead.r - 2 * rel.r + behind.r) / h**2
    beta_dd = (wrap_angle(ahead.beta - rel.beta) - wrap_angle(rel.beta - behind.beta)) / h**2
    f, b = dynamics_terms(rel.r, rel.r_dot, rel.beta_dot, pursuers[:, 3], rel.alpha)
    predicted = f + np.einsum("nij,nj->ni", b, np.column_stack([accel, omega]))
    assert predicted[:, 0] == pytest.approx(r_dd, rel=1e-4, abs=1e-4)
    assert predicted[:, 1] == pytest.approx(beta_dd, rel=1e-4, abs=1e-5)


@pytest.mark.parametrize("seed", range(5))
def test_a_manoeuvring_prey_adds_its_own_terms_to_the_relative_dynamics(seed):
    """[r'', beta''] = f + B u + g with the prey accelerating and turning; f + B u alone, the
    paper's eq. 14, misses by g."""
    rng = np.random.default_rng(200 + seed)
    pursuers, prey = _random_scene(rng)
    accel, omega = rng.uniform(-5, 5, 4), rng.uniform(-1, 1, 4)
    prey_accel, prey_turn = rng.uniform(-5, 5), rng.uniform(-1, 1)
    h = 1e-3

    def at(t):
        p = integrate_unicycle(pursuers, accel, omega, t, *WIDE)[0]
        q = integrate_unicycle(prey, np.float64(prey_accel), np.float64(prey_turn), t, *WIDE)[0]
        return relative_kinematics(p, q)

    rel, ahead, behind = relative_kinematics(pursuers, prey), at(h), at(-h)
    measured = np.column_stack(
        [
            (ahead.r - 2 * rel.r + behind.r) / h**2,
            (wrap_angle(ahead.beta - rel.beta) - wrap_angle(rel.beta - behind.beta)) / h**2,
        ]
    )
    f, b = dynamics_terms(rel.r, rel.r_dot, rel.beta_dot, pursuers[:, 3], rel.alpha)
    eq14 = f + np.einsum("nij,nj->ni", b, np.column_stack([accel, omega]))
    g = prey_manoeuvre_terms(rel.r, prey[3], prey[2] - rel.beta, prey_accel, prey_turn)
    assert eq14 + g == pytest.approx(measured, rel=1e-4, abs=1e-4)
    assert np.abs(eq14 - measured).max() > 100 * np.abs(eq14 + g - measured).max()


def test_input_matrix_inverse_and_determinant():
    rng = np.random.default_rng(7)
    r, v, alpha = rng.uniform(1, 60, 50), rng.uniform(0.5, 20, 50), rng.uniform(-np.pi, np.pi, 50)
    _, b = dynamics_terms(r, np.zeros(50), np.zeros(50), v, alpha)
    b_inv = input_matrix_inverse(r, v, alpha)
    assert np.allclose(b @ b_inv, np.eye(2), atol=1e-12)
    assert np.allclose(np.linalg.det(b), v / r)


def test_relative_kinematics_finite_on_top_of_the_prey_and_far_away():
    prey = np.array([0.0, 0.0, 1.0, 10.0])
    pursuers = np.array([[0.0, 0.0, 0.5, 0.0], [5e6, -3e6, 0.0, 20.0]])
    rel = relative_kinematics(pursuers, prey)
    for value in rel:
        assert np.isfinite(value).all()
    f, b = dynamics_terms(rel.r, rel.r_dot, rel.beta_dot, pursuers[:, 3], rel.alpha)
    assert np.isfinite(f).all() and np.isfinite(b).all()


def test_formation_errors_wrap_the_bearing():
    rel = relative_kinematics(np.array([[10.0, 0.0, 0.0, 0.0]]), np.array([0.0, 0.0, 0.0, 0.0]))
    err_r, err_beta = formation_errors(rel, np.array([-3.0]), 10.0)
    assert err_r[0] == pytest.approx(0.0)
    assert err_beta[0] == pytest.approx(wrap_angle(np.pi + 3.0))


def test_slots_are_equally_spaced():
    slots = slot_angles(5, 0.3)
    gaps = wrap_angle(np.diff(np.concatenate([slots, slots[:1]])))
    assert np.allclose(gaps, 2 * np.pi / 5)


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_nearest_assignment_is_optimal(n):
    rng = np.random.default_rng(n)
    beta = rng.uniform(-np.pi, np.pi, (200, n))
    offset = 0.4
    assigned = assign_slots(beta, n, offset, "nearest")
    slots = slot_angles(n, offset)
    travel = np.abs(wrap_angle(beta - assigned)).sum(axis=1)
    best = np.full(200, np.inf)
    for perm in itertools.permutations(range(n)):
        best = np.minimum(best, np.abs(wrap_angle(beta - slots[list(perm)])).sum(axis=1))
    assert np.allclose(travel, best)
    # each episode uses every slot once
    assert np.allclose(np.sort(assigned, axis=1), np.sort(np.broadcast_to(slots, (200, n)), axis=1))


def test_fixed_assignment():
    beta = np.zeros((2, 3))
    assert np.allclose(assign_slots(beta, 3, 0.0, "fixed"), slot_angles(3, 0.0))
