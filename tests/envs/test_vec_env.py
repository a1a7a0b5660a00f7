"""The SB3 vector environment against SB3's contract."""

import numpy as np
import pytest
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecCheckNan, VecMonitor, VecNormalize

import hunting_env
from hunting_env import HuntingConfig
from hunting_env.envs.vec_env import HuntingVecEnv


def test_slots_are_pursuers_of_episodes_and_match_the_parallel_env():
    venv = HuntingVecEnv(HuntingConfig(prey_mode="reactive_noisy"), num_episodes=4)
    assert venv.num_envs == 12
    venv.seed(7)
    obs = venv.reset()
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (30, 12, 2)).astype(np.float32)
    env = hunting_env.parallel_env(prey_mode="reactive_noisy")
    pobs, _ = env.reset(seed=7 + 2)  # episode 2 is seeded 7 + 2
    assert np.array_equal(obs[6:9], np.stack(list(pobs.values())))
    for k in range(30):
        obs, rewards, dones, _ = venv.step(actions[k])
        pobs, prew, *_ = env.step({a: actions[k, 6 + i] for i, a in enumerate(env.agents)})
        assert np.array_equal(obs[6:9], np.stack(list(pobs.values())))
        assert rewards[6:9] == pytest.approx(list(prew.values()), rel=1e-6)


def test_terminal_observation_truncation_and_success_flags():
    cfg = HuntingConfig(max_cycles=6)
    venv = HuntingVecEnv(cfg, num_episodes=2)
    venv.seed(0)
    venv.reset()
    twin = hunting_env.parallel_env(config=cfg)
    twin.reset(seed=1)
    zero = np.zeros((6, 2), dtype=np.float32)
    for _ in range(5):
        _, _, dones, infos = venv.step(zero)
        assert not dones.any() and all(info == {} for info in infos)
        last, *_ = twin.step({a: np.zeros(2) for a in twin.agents})
    last, *_ = twin.step({a: np.zeros(2) for a in twin.agents})
    obs, _, dones, infos = venv.step(zero)
    assert dones.all()
    for i, agent in enumerate(twin.possible_agents):
        info = infos[3 + i]
        assert np.array_equal(info["terminal_observation"], last[agent])
        assert info["TimeLimit.truncated"] is True and info["is_success"] is False
        assert not np.array_equal(obs[3 + i], last[agent])  # already the next episode
    assert venv.last_infos["time"].tolist() == [0.0, 0.0]


def test_attributes_methods_and_images():
    venv = HuntingVecEnv(num_episodes=2, render_mode="rgb_array")
    venv.reset()
    assert venv.get_attr("n_pursuers") == [3] * 6
    assert venv.get_attr("render_mode", indices=[0, 1]) == ["rgb_array"] * 2
    venv.set_attr("capture_reward", 5.0)
    assert venv.get_attr("capture_reward", 0) == [5.0]
    with pytest.raises(ValueError, match="capture_reward=-1"):
        venv.set_attr("capture_reward", -1.0)
    with pytest.raises(ValueError, match="capture_bonus=5.0 is a weight of reward version 1"):
        venv.set_attr("capture_bonus", 5.0)  # the other version's weight changes nothing
    with pytest.raises(ValueError, match="indices=None"):
        venv.set_attr("capture_reward", 1.0, indices=[0])
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        venv.get_attr("nope")
    assert venv.env_method("seed", 3, indices=[0]) == [[3, 3, 3, 4, 4, 4]]
    assert venv.env_is_wrapped(VecNormalize) == [False] * 6
    images = venv.get_images()
    assert len(images) == 6 and images[0].shape == (600, 600, 3)
    assert images[0] is images[2] and images[3] is not images[0]
    assert not np.array_equal(images[0], images[3])  # each episode draws its own bodies
    with pytest.raises(ValueError, match="non-finite"):
        venv.step(np.full((6, 2), np.nan))


def test_vec_check_nan_finds_nothing():
    venv = VecCheckNan(
        HuntingVecEnv(prey_mode="mixed", num_episodes=8, max_cycles=40), raise_exception=True
    )
    venv.seed(0)
    venv.reset()
    rng = np.random.default_rng(0)
    for _ in range(200):
        venv.step(rng.uniform(-3, 3, (24, 2)).astype(np.float32))


def _first_rollout(seed):
    torch.set_num_threads(1)
    venv = VecNormalize(VecMonitor(HuntingVecEnv(num_episodes=4, max_cycles=50)))
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=64, n_epochs=1, seed=seed, device="cpu")
    model.learn(total_timesteps=32 * 12)
    buffer = model.rollout_buffer
    return buffer.observations.copy(), buffer.actions.copy(), buffer.rewards.copy()


def test_ppo_trains_and_same_seed_gives_same_rollout():
    a, b, c = _first_rollout(0), _first_rollout(0), _first_rollout(1)
    for x, y in zip(a, b):
        assert np.array_equal(x, y)
    assert not np.array_equal(a[0], c[0])


def test_supersuit_route_works():
    import supersuit

    env = hunting_env.parallel_env(max_cycles=30)
    venv = supersuit.pettingzoo_env_to_vec_env_v1(env)
    venv = supersuit.concat_vec_envs_v1(venv, 2, num_cpus=0, base_class="stable_baselines3")
    obs = venv.reset()
    assert obs.shape == (6, 12)
    for _ in range(40):
        obs, rewards, dones, infos = venv.step(np.zeros((6, 2), dtype=np.float32))
    assert np.isfinite(obs).all() and np.isfinite(rewards).all()


def test_several_team_sizes_in_one_vector_env():
    configs = [HuntingConfig(n_pursuers=n, obs_version=1, prey_mode="reactive") for n in (3, 5)]
    venv = HuntingVecEnv(configs, num_episodes=2)
    assert venv.num_envs == 2 * 3 + 2 * 5 and venv.num_episodes == 4
    assert venv.observation_space.shape == (19,)
    assert venv.get_attr("n_pursuers") == [3] * 6 + [5] * 10
    assert venv.get_attr("n", indices=[5, 6]) == [3, 5]
    with pytest.raises(IndexError, match="out of range"):
        venv.get_attr("n", indices=[99])
    # episodes are seeded in order over the groups: the first 5-pursuer episode is seed + 2
    assert venv.seed(10) == [10] * 3 + [11] * 3 + [12] * 5 + [13] * 5
    obs = venv.reset()
    twin = hunting_env.parallel_env(config=configs[1])
    pobs, _ = twin.reset(seed=13)
    assert np.array_equal(obs[11:16], np.stack(list(pobs.values())))
    rng = np.random.default_rng(0)
    for _ in range(20):
        actions = rng.uniform(-1, 1, (16, 2)).astype(np.float32)
        obs, rewards, dones, _ = venv.step(actions)
        pobs, prew, *_ = twin.step({a: actions[11 + i] for i, a in enumerate(twin.agents)})
        assert np.array_equal(obs[11:16], np.stack(list(pobs.values())))
        assert rewards[11:16] == pytest.approx(list(prew.values()), rel=1e-6)
    assert len(venv.last_infos) == 2 and venv.last_infos[1]["distance_error"].shape == (2, 5)
    venv.set_attr("prey_speed", 12.0)
    assert venv.get_attr("prey_speed") == [12.0] * 16


def test_a_mixture_must_share_one_observation_space():
    with pytest.raises(ValueError, match="obs_version and obs_distance_clip"):
        HuntingVecEnv([HuntingConfig(), HuntingConfig(obs_version=1)])
    with pytest.raises(ValueError, match="empty sequence"):
        HuntingVecEnv([])


def test_sb3_ppo_learns_on_a_mixture():
    torch.set_num_threads(1)
    configs = [HuntingConfig(n_pursuers=n, obs_version=1, max_cycles=40) for n in (3, 4)]
    venv = VecMonitor(HuntingVecEnv(configs, num_episodes=2))
    model = PPO("MlpPolicy", venv, n_steps=16, batch_size=56, n_epochs=1, seed=0, device="cpu")
    model.learn(total_timesteps=16 * 14)
    assert model.rollout_buffer.observations.reshape(-1, 19).shape == (16 * 14, 19)
    assert model.num_timesteps == 16 * 14
