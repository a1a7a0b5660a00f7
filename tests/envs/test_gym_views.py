"""The Gymnasium views: checkers of Gymnasium and SB3, registration, equivalence."""

import importlib

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import hunting_env
from hunting_env import CentralizedHuntingEnv, SinglePursuerHuntingEnv
from hunting_env.observe.observation import OBS_DIM, OBS_DIM_V1

IDS = ["hunting_env/HuntingCentralized-v0", "hunting_env/HuntingSinglePursuer-v0"]


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("mode", ["straight", "reactive_noisy"])
def test_checkers_pass(env_id, mode):
    env = gym.make(env_id, prey_mode=mode)
    check_env(env.unwrapped, skip_render_check=False)
    sb3_check_env(gym.make(env_id, prey_mode=mode).unwrapped, warn=True)


@pytest.mark.parametrize("version", [0, 2])
def test_centralized_view_matches_parallel_env(version):
    central = gym.make(f"hunting_env/HuntingCentralized-v{version}", n_pursuers=4)
    parallel = importlib.import_module(f"hunting_env.hunting_v{version}").parallel_env(n_pursuers=4)
    obs, info = central.reset(seed=11)
    pobs, _ = parallel.reset(seed=11)
    assert obs.shape == (4 * (OBS_DIM if version == 0 else OBS_DIM_V1),)
    assert np.array_equal(obs, np.concatenate([pobs[a] for a in parallel.agents]))
    rng = np.random.default_rng(1)
    for _ in range(30):
        action = rng.uniform(-1, 1, 8).astype(np.float32)
        obs, reward, *_ = central.step(action)
        pobs, prew, *_ = parallel.step(
            {a: action[2 * i : 2 * i + 2] for i, a in enumerate(parallel.agents)}
        )
        assert np.array_equal(obs, np.concatenate([pobs[a] for a in parallel.possible_agents]))
        assert reward == pytest.approx(np.mean(list(prew.values())))


def test_single_pursuer_uses_the_given_teammate_policy():
    calls = []

    def still(obs):
        calls.append(obs.shape)
        return np.zeros((obs.shape[0], 2))

    env = SinglePursuerHuntingEnv(n_pursuers=3, learner=1, teammate_policy=still)
    obs, _ = env.reset(seed=0)
    parallel = hunting_env.parallel_env(n_pursuers=3)
    pobs, _ = parallel.reset(seed=0)
    assert np.array_equal(obs, pobs["pursuer_1"])
    obs, *_ = env.step(np.array([1.0, 0.5]))
    pobs, *_ = parallel.step(
        {"pursuer_0": np.zeros(2), "pursuer_1": np.array([1.0, 0.5]), "pursuer_2": np.zeros(2)}
    )
    assert np.array_equal(obs, pobs["pursuer_1"])
    assert calls == [(2, OBS_DIM)]


def test_single_pursuer_default_teammates_are_the_cooperative_law():
    from hunting_env.baselines.lyapunov import LyapunovPolicy

    env = gym.make("hunting_env/HuntingSinglePursuer-v0").unwrapped
    assert isinstance(env.teammate_policy, LyapunovPolicy) and env.teammate_policy.cooperative


def test_view_errors():
    with pytest.raises(ValueError, match="learner=3"):
        SinglePursuerHuntingEnv(n_pursuers=3, learner=3)
    with pytest.raises(ValueError, match="teammate_policy's actions have shape"):
        env = SinglePursuerHuntingEnv(teammate_policy=lambda obs: np.zeros(5))
        env.reset(seed=0)
        env.step(np.zeros(2))
    env = CentralizedHuntingEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="non-finite"):
        env.step(np.array([0, 0, np.nan, 0, 0, 0]))
    with pytest.raises(ValueError, match=r"shape \(4,\)"):
        env.step(np.zeros(4))
    with pytest.raises(ValueError, match="not supported"):
        env.reset(options={"x": 1})
