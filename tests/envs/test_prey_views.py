"""The views for training a prey: the Gymnasium view (one prey against a pursuer team) and
the SB3 vector env, against the PettingZoo environment's own episodes."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import hunting_env
from hunting_env import HuntingConfig, PreyHuntingEnv
from hunting_env.baselines import CooperativeLyapunovPolicy
from hunting_env.envs.vec_env import PreyVecEnv


@pytest.mark.parametrize("version", [0, 1])
def test_the_prey_view_passes_gymnasiums_checker(version):
    env = gym.make(f"hunting_env/HuntingPrey-v{version}", max_cycles=40)
    check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(env.unwrapped, warn=True)
    assert env.unwrapped.config.prey_mode == "agent"
    assert env.observation_space.shape == (23,) and env.action_space.shape == (1,)


def _turns(steps, seed=0):
    return np.random.default_rng(seed).uniform(-1, 1, (steps, 1)).astype(np.float32)


def test_the_prey_view_plays_the_parallel_envs_episode():
    """Same seed, same prey actions, the cooperative law for the pursuers: the view's episode
    is the ParallelEnv's, bit for bit."""
    view = PreyHuntingEnv(max_cycles=120)
    env = hunting_env.parallel_env(prey_mode="agent", max_cycles=120)
    law = CooperativeLyapunovPolicy(env.config)
    obs, _ = view.reset(seed=9)
    observations, _ = env.reset(seed=9)
    assert np.array_equal(obs, observations["prey_0"])
    for turn in _turns(120):
        obs, reward, terminated, truncated, info = view.step(turn)
        team = law(np.stack([observations[a] for a in env.pursuers]))
        actions = {**dict(zip(env.pursuers, team)), "prey_0": turn}
        observations, rewards, terminations, truncations, _ = env.step(actions)
        assert np.array_equal(obs, observations["prey_0"])
        assert reward == rewards["prey_0"]
        assert terminated == terminations["prey_0"] and truncated == truncations["prey_0"]
        if terminated or truncated:
            break
    assert info["is_success"] == (not info["captured"])  # the prey's success is its escape


def test_the_prey_vec_env_plays_the_views_seeded_episodes():
    venv = PreyVecEnv(num_episodes=3, max_cycles=60)
    venv.seed(20)
    obs = venv.reset()
    views = [PreyHuntingEnv(max_cycles=60) for _ in range(3)]
    firsts = [view.reset(seed=20 + b)[0] for b, view in enumerate(views)]
    assert np.array_equal(obs, np.stack(firsts))
    turns = _turns(60, seed=1)
    ended_at = []
    for step, turn in enumerate(turns):
        obs, rewards, dones, infos = venv.step(np.repeat(turn[None], 3, axis=0))
        for b, view in enumerate(views):
            view_obs, reward, terminated, truncated, info = view.step(turn)
            assert rewards[b] == np.float32(reward)
            assert dones[b] == (terminated or truncated)
            if dones[b]:
                ended_at.append(step)
                assert np.array_equal(infos[b]["terminal_observation"], view_obs)
                assert infos[b]["is_success"] == info["is_success"]
                assert infos[b]["TimeLimit.truncated"] == truncated
            else:
                assert np.array_equal(obs[b], view_obs)
    assert ended_at  # the episodes' ends were compared too


def test_the_prey_vec_env_takes_any_pursuer_team_and_refuses_bad_input():
    calls = []

    def team(obs):
        calls.append(obs.shape)
        return np.zeros(obs.shape[:-1] + (2,), dtype=np.float32)

    fast = HuntingConfig(prey_speed=14.0)
    venv = PreyVecEnv([HuntingConfig(), fast], num_episodes=2, pursuers=team)
    assert venv.num_envs == 4 and venv.get_attr("prey_speed") == [10.0, 10.0, 14.0, 14.0]
    venv.reset()
    venv.step(np.zeros((4, 1)))
    assert calls == [(2, 3, 12), (2, 3, 12)]  # one batched call per configuration
    with pytest.raises(ValueError, match="non-finite"):
        venv.step(np.full((4, 1), np.nan))
    with pytest.raises(ValueError, match="different team sizes"):
        PreyVecEnv([HuntingConfig(), HuntingConfig(n_pursuers=4)])
    with pytest.raises(ValueError, match="unknown policy 'nobody'"):
        PreyVecEnv(pursuers="nobody")
    with pytest.raises(AttributeError, match="'n_pursuers' cannot be set"):
        venv.set_attr("n_pursuers", 4)
    venv.set_attr("capture_tol_r", 2.0)
    assert venv.get_attr("capture_tol_r") == [2.0] * 4


def test_pursuers_train_against_a_prey_policy_as_against_the_built_in_prey():
    from hunting_env.envs.vec_env import HuntingVecEnv

    scripted = HuntingVecEnv(HuntingConfig(prey_mode="reactive"), num_episodes=3)
    against = HuntingVecEnv(HuntingConfig(), num_episodes=3, prey="reactive")
    assert against.config.prey_mode == "agent"
    for venv in (scripted, against):
        venv.seed(4)
    first = scripted.reset(), against.reset()
    assert np.array_equal(*first)
    rng = np.random.default_rng(0)
    for _ in range(80):
        actions = rng.uniform(-1, 1, (9, 2))
        (a, ra, da, _), (b, rb, db, _) = scripted.step(actions), against.step(actions)
        assert np.allclose(a, b, atol=1e-4) and np.allclose(ra, rb, atol=1e-3)
        assert np.array_equal(da, db)
    turning = against.sims[0].state.controls[:, -1, 1]
    assert np.abs(turning).max() > 0  # the policy did steer the prey
    with pytest.raises(ValueError, match="prey='cat' is invalid"):
        HuntingVecEnv(num_episodes=1, prey="cat")
