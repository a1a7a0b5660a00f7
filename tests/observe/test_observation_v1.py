"""Observation version 1 (``Hunting-v1``), episodes that go on after capture, and version 0
unchanged bit for bit."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from pettingzoo.test import parallel_api_test
from recordings import make_again_at_the_recordings_simd

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig, hunting_v1
from hunting_env.baselines import POLICIES
from hunting_env.model.dynamics import THETA, X, Y
from hunting_env.observe.observation import (
    ALONG_VELOCITY,
    CROSS_VELOCITY,
    FINE_ERR_BETA,
    FINE_ERR_R,
    OBS_DIM,
    OBS_DIM_V1,
    OBS_FIELDS_V1,
    PREY_HEADING_COS,
    PREY_HEADING_SIN,
    PREY_TURN_RATE,
)

BACKENDS = ["numpy", "numba"]
GOLDEN = Path(__file__).parents[1] / "data" / "v0_episodes.npz"


def random_rollout(cfg, backend, steps=120, envs=6, seed=5):
    """Yield ``(sim, obs)`` along random-action episodes."""
    sim = BatchedHunting(cfg, num_envs=envs, seed=seed, backend=backend, autoreset=True)
    obs = sim.reset()
    rng = np.random.default_rng(seed)
    yield sim, obs
    for _ in range(steps):
        obs = sim.step(rng.uniform(-1, 1, (envs, cfg.n_pursuers, 2))).obs
        yield sim, obs


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("mode", ["reactive", "random", "mixed"])
@pytest.mark.parametrize("n", [2, 3, 6])
def test_v1_fields_equal_their_closed_forms(backend, mode, n):
    cfg = HuntingConfig(prey_mode=mode, n_pursuers=n, obs_version=1, prey_speed=12.0)
    space = hunting_v1.parallel_env(prey_mode=mode, n_pursuers=n).observation_space("pursuer_0")
    assert space.shape == (OBS_DIM_V1,) and len(OBS_FIELDS_V1) == 19
    for sim, obs in random_rollout(cfg, backend):
        assert obs.shape == (6, n, OBS_DIM_V1) and obs.dtype == np.float32
        assert all(space.contains(o) for o in obs.reshape(-1, OBS_DIM_V1))
        state = sim.state
        pursuers, prey = state.pursuers, state.prey
        # the prey's turn rate of the last step, against the simulator state
        turn = state.controls[:, -1, 1] / cfg.prey_omega_max
        assert np.allclose(obs[..., PREY_TURN_RATE], turn[:, None], atol=1e-6)
        # its heading relative to the line of sight, from the positions
        los = np.arctan2(prey[:, None, Y] - pursuers[..., Y], prey[:, None, X] - pursuers[..., X])
        relative = prey[:, None, THETA] - los
        assert np.allclose(obs[..., PREY_HEADING_SIN], np.sin(relative), atol=1e-6)
        assert np.allclose(obs[..., PREY_HEADING_COS], np.cos(relative), atol=1e-6)
        meas = sim.measurement
        assert np.allclose(obs[..., FINE_ERR_R], np.tanh(meas.err_r / 2.0), atol=1e-6)
        assert np.allclose(obs[..., FINE_ERR_BETA], np.tanh(meas.err_beta / 0.2), atol=1e-6)
        speed = pursuers[..., 3] / cfg.v_max
        heading = pursuers[..., THETA] - los
        assert np.allclose(obs[..., CROSS_VELOCITY], speed * np.sin(heading), atol=1e-6)
        assert np.allclose(obs[..., ALONG_VELOCITY], speed * np.cos(heading), atol=1e-6)


@pytest.mark.parametrize("backend", BACKENDS)
def test_v1_starts_with_the_v0_observation_and_changes_nothing_else(backend):
    runs = {}
    for version in (0, 1):
        cfg = HuntingConfig(prey_mode="mixed", obs_version=version)
        runs[version] = [
            (obs.copy(), sim.state.bodies.copy()) for sim, obs in random_rollout(cfg, backend)
        ]
    for (obs0, bodies0), (obs1, bodies1) in zip(runs[0], runs[1]):
        assert np.array_equal(obs1[..., :OBS_DIM], obs0) and np.array_equal(bodies0, bodies1)


def test_v0_is_unchanged_bit_for_bit(tmp_path):
    """The episodes recorded with release 0.1.0, made again by this release with the same
    script (``tests/data/make_v0_episodes.py``) at the recording's SIMD level, are the same
    numbers exactly: random actions on both backends, and the cooperative law's captures."""
    again = tmp_path / "v0_episodes.npz"
    make_again_at_the_recordings_simd(GOLDEN.with_name("make_v0_episodes.py"), again)
    golden, made = np.load(GOLDEN), np.load(again)
    assert sorted(made.files) == sorted(golden.files)
    for key in golden.files:
        assert np.array_equal(made[key], golden[key]), key
    # the capture (and its bonus) is part of what is compared
    assert golden["numpy_capture_terminated"].any() and golden["numba_capture_terminated"].any()


@pytest.mark.parametrize("backend", BACKENDS)
def test_v0_agrees_with_the_recording_at_this_machines_simd_level(backend):
    """In this process, whatever numpy's SIMD level: the same episodes within 1e-12."""
    golden = np.load(GOLDEN)
    for mode in ("mixed", "reactive_noisy"):
        # version 0: the observation of obs_version=0 and the reward of reward_version=1
        cfg = HuntingConfig(prey_mode=mode, n_pursuers=3, max_cycles=60, reward_version=1)
        sim = BatchedHunting(cfg, num_envs=4, seed=7, backend=backend, autoreset=True)
        obs, rewards = [sim.reset().copy()], []
        rng = np.random.default_rng(0)
        for _ in range(80):
            out = sim.step(rng.uniform(-1, 1, (4, 3, 2)))
            obs.append(out.obs.copy())
            rewards.append(out.rewards.copy())
        np.testing.assert_allclose(
            np.stack(obs), golden[f"{backend}_{mode}_obs"], rtol=0, atol=1e-12
        )
        np.testing.assert_allclose(
            np.stack(rewards), golden[f"{backend}_{mode}_rewards"], rtol=0, atol=1e-12
        )


@pytest.mark.parametrize("backend", BACKENDS)
def test_capture_need_not_end_the_episode(backend):
    base = HuntingConfig(prey_mode="straight", max_cycles=400, reward_version=1, capture_bonus=50.0)
    rewards, success, terminated, captured = {}, {}, {}, {}
    for ends in (True, False):
        cfg = base.replace(terminate_on_capture=ends)
        sim = BatchedHunting(cfg, num_envs=2, seed=11, backend=backend)
        law = POLICIES["cooperative"](cfg)
        obs = sim.reset()
        steps = []
        for _ in range(400):
            steps.append(sim.step(law(obs)))
            obs = steps[-1].obs
        rewards[ends] = np.stack([s.rewards for s in steps])
        terminated[ends] = np.stack([s.terminated for s in steps])
        success[ends] = np.stack([s.infos["is_success"] for s in steps])
        captured[ends] = np.stack([s.infos["captured"] for s in steps])
        assert not np.stack([s.truncated for s in steps])[:-1].any()
    first = terminated[True].argmax(axis=0)
    assert terminated[True].any(axis=0).all() and not terminated[False].any()
    for b in range(2):
        k = first[b]
        # identical up to the capture; the bonus once, at the capture, in both
        assert np.array_equal(rewards[True][: k + 1, b], rewards[False][: k + 1, b])
        bonus = rewards[False][:, b].max(axis=-1) > 40.0
        assert np.flatnonzero(bonus).tolist() == [k]
        # is_success stays true from the capture on, even if the ring breaks afterwards
        assert not success[False][:k, b].any() and success[False][k:, b].all()
        assert captured[False][k, b]


def test_v1_passes_the_checkers():
    parallel_api_test(hunting_v1.parallel_env(prey_mode="mixed"), num_cycles=200)
    assert hunting_v1.parallel_env().metadata["name"] == "hunting_v1"
    state = hunting_v1.parallel_env(n_pursuers=4)
    state.reset(seed=0)
    assert state.state().shape == (4 * OBS_DIM_V1 + 1,) == state.state_space.shape
    from gymnasium.utils.env_checker import check_env

    for name in ("HuntingCentralized", "HuntingSinglePursuer"):
        env = gym.make(f"hunting_env/{name}-v1").unwrapped
        check_env(env)
        size = env.observation_space.shape[0]
        assert size in (OBS_DIM_V1, 3 * OBS_DIM_V1)
        assert gym.make(f"hunting_env/{name}-v0").observation_space.shape[0] in (OBS_DIM, 36)


def test_v1_in_pettingzoos_registry():
    import pettingzoo

    if not hasattr(pettingzoo, "make"):
        pytest.skip("PettingZoo before 1.27 has no registry (the package's test matrix has one)")
    for form in ("parallel", "aec"):
        env = pettingzoo.make(form, hunting_env.PETTINGZOO_ID_V1)
        assert env.observation_space("pursuer_0").shape == (OBS_DIM_V1,)


def test_the_scripted_laws_act_the_same_on_both_versions():
    for name in ("cooperative", "individual"):
        actions = []
        for version in (0, 1):
            cfg = HuntingConfig(prey_mode="reactive", obs_version=version)
            sim = BatchedHunting(cfg, num_envs=3, seed=2)
            law = POLICIES[name](cfg)
            obs = sim.reset()
            taken = []
            for _ in range(50):
                taken.append(law(obs))
                obs = sim.step(taken[-1]).obs
            actions.append(np.stack(taken))
        assert np.array_equal(actions[0], actions[1])


def test_invalid_versions_are_refused():
    for bad in (2, True, "1", 1.5):
        with pytest.raises(ValueError, match="obs_version"):
            HuntingConfig(obs_version=bad)
    with pytest.raises(ValueError, match="terminate_on_capture"):
        HuntingConfig(terminate_on_capture=1)
    assert HuntingConfig(obs_version=np.int64(1)).obs_version == 1
