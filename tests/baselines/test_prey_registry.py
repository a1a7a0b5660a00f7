"""A prey behaviour added in this file alone (``prey.register_prey_behaviour``) is selectable by
name everywhere, is drawn by ``mixed`` as often as the built-in ones, and steers the prey alike
on both backends."""

import gymnasium as gym
import numpy as np
import pytest

import hunting_env
from hunting_env import PREY_MODES, BatchedHunting, HuntingConfig
from hunting_env.envs.vec_env import HuntingVecEnv
from hunting_env.model import prey
from hunting_env.model.compiled import njit
from hunting_env.model.dynamics import THETA, X, Y, wrap_angle, wrap_angle_one


def flee_nearest(pursuers, prey_state, k_omega):
    """Turn straight away from the nearest pursuer."""
    dx = prey_state[..., None, X] - pursuers[..., X]
    dy = prey_state[..., None, Y] - pursuers[..., Y]
    nearest = np.argmin(dx * dx + dy * dy, axis=-1)[..., None]
    away = np.arctan2(
        np.take_along_axis(dy, nearest, -1)[..., 0], np.take_along_axis(dx, nearest, -1)[..., 0]
    )
    return k_omega * wrap_angle(away - prey_state[..., THETA])


@njit
def flee_nearest_one(bodies, n, k_omega):
    best, nearest = np.inf, 0
    for i in range(n):
        d = (bodies[n, X] - bodies[i, X]) ** 2 + (bodies[n, Y] - bodies[i, Y]) ** 2
        if d < best:
            best, nearest = d, i
    away = np.arctan2(bodies[n, Y] - bodies[nearest, Y], bodies[n, X] - bodies[nearest, X])
    return k_omega * wrap_angle_one(away - bodies[n, THETA])


@pytest.fixture
def flee():
    code = prey.register_prey_behaviour("flee_nearest", flee_nearest, flee_nearest_one)
    yield code
    prey.unregister_prey_behaviour("flee_nearest")


def test_the_new_behaviour_is_a_choice_while_registered(flee):
    assert flee == len(prey.BUILT_IN)
    assert "flee_nearest" in PREY_MODES and PREY_MODES[-1] == "mixed"
    assert HuntingConfig(prey_mode="flee_nearest").prey_mode == "flee_nearest"


def test_mixed_draws_the_new_behaviour_as_often_as_the_others(flee):
    sim = BatchedHunting(HuntingConfig(prey_mode="mixed"), num_envs=10_000, seed=0)
    sim.reset()
    counts = np.bincount(sim.state.prey_mode, minlength=flee + 1)
    assert len(counts) == flee + 1
    # 2,000 expected each; the binomial standard deviation is 40
    assert np.all(np.abs(counts - 2_000) < 200), counts


@pytest.mark.slow
def test_both_backends_steer_the_new_behaviour_alike(flee):
    cfg = HuntingConfig(prey_mode="mixed", n_pursuers=4, prey_omega_max=10.0, prey_k_omega=2.0)
    actions = np.random.default_rng(1).uniform(-1, 1, (120, 64, 4, 2))
    runs = {}
    for backend in ("numpy", "numba"):
        sim = BatchedHunting(cfg, num_envs=64, seed=3, backend=backend, autoreset=False)
        sim.reset()
        turns, before = [], []
        for step_actions in actions:
            before.append(sim.state.bodies.copy())
            sim.step(step_actions)
            turns.append(sim.state.controls[:, -1, 1].copy())
        runs[backend] = (np.array(before), np.array(turns), sim.state.prey_mode)
    (bodies, numpy_turns, modes), (_, numba_turns, _) = runs.values()
    assert np.allclose(numpy_turns, numba_turns, atol=1e-9)
    fleeing = modes == flee
    assert fleeing.any()
    # the prey of the new behaviour turns by its law, evaluated at the start of each step
    n = cfg.n_pursuers
    expected = flee_nearest(bodies[:, fleeing, :n], bodies[:, fleeing, n], cfg.prey_k_omega)
    assert np.allclose(numpy_turns[:, fleeing], expected, atol=1e-12)
    assert np.abs(expected).max() > 0.1


@pytest.mark.slow
def test_every_entry_point_accepts_the_new_behaviour(flee):
    parallel = hunting_env.parallel_env(prey_mode="flee_nearest", backend="numba")
    parallel.reset(seed=0)
    parallel.step({agent: np.zeros(2, dtype=np.float32) for agent in parallel.agents})
    assert (parallel.sim.state.prey_mode == flee).all()

    hunting_env.envs.gym_envs.register_envs()
    view = gym.make("hunting_env/HuntingCentralized-v1", prey_mode="flee_nearest")
    view.reset(seed=0)
    view.step(view.action_space.sample())
    assert (view.unwrapped.sim.state.prey_mode == flee).all()

    venv = HuntingVecEnv(num_episodes=2, prey_mode="flee_nearest")
    venv.reset()
    venv.step(np.zeros((venv.num_envs, 2), dtype=np.float32))
    assert (venv.sims[0].state.prey_mode == flee).all()
    assert HuntingConfig.from_scenario("reactive", prey_mode="flee_nearest").prey_mode == (
        "flee_nearest"
    )


def test_unregistering_restores_the_built_in_step(flee):
    from hunting_env.core import compiled_step as kernels

    BatchedHunting(HuntingConfig(prey_mode="mixed"), num_envs=2, backend="numba").reset()
    assert kernels.step_kernel_for_registry() is not kernels.step_kernel
    prey.unregister_prey_behaviour("flee_nearest")
    try:
        assert kernels.step_kernel_for_registry() is kernels.step_kernel
        assert "flee_nearest" not in PREY_MODES
        with pytest.raises(ValueError, match="prey_mode='flee_nearest' is invalid; allowed:"):
            HuntingConfig(prey_mode="flee_nearest")
    finally:
        prey.register_prey_behaviour("flee_nearest", flee_nearest, flee_nearest_one)


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("mixed", "exists already"),
        ("reactive", "exists already"),
        ("not a name", "is invalid; allowed: a Python identifier"),
    ],
)
def test_a_bad_registration_is_refused_by_name(name, message):
    with pytest.raises(ValueError, match=message):
        prey.register_prey_behaviour(name, flee_nearest, flee_nearest_one)
    assert prey.prey_behaviours() == prey.BUILT_IN


def test_built_in_behaviours_cannot_be_removed():
    with pytest.raises(ValueError, match="'straight' is built in"):
        prey.unregister_prey_behaviour("straight")
    with pytest.raises(ValueError, match="no prey behaviour 'ghost'; registered:"):
        prey.unregister_prey_behaviour("ghost")


@pytest.mark.slow
def test_unregistering_under_a_running_episode_says_so(flee):
    sim = BatchedHunting(HuntingConfig(prey_mode="flee_nearest"), num_envs=2, seed=0)
    sim.reset()
    prey.unregister_prey_behaviour("flee_nearest")
    try:
        with pytest.raises(RuntimeError, match=r"\['flee_nearest'\] were unregistered"):
            sim.step(np.zeros((2, 3, 2)))
        with pytest.raises(RuntimeError, match="unregistered"):
            sim.reset()
    finally:
        prey.register_prey_behaviour("flee_nearest", flee_nearest, flee_nearest_one)
    sim.reset()  # registered again at the same code: the batch goes on
    sim.step(np.zeros((2, 3, 2)))


def test_a_scalar_law_that_numba_cannot_call_is_refused_at_registration():
    from hunting_env.model.compiled import AVAILABLE

    if not AVAILABLE:
        pytest.skip("without numba every scalar form is plain Python")

    def plain(bodies, n, k_omega):
        return 0.0

    with pytest.raises(TypeError, match="decorate it with hunting_env.model.compiled.njit"):
        prey.register_prey_behaviour("plain_law", flee_nearest, plain)
    assert "plain_law" not in PREY_MODES
