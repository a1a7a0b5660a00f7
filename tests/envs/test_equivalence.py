"""One seeded episode, the same through every entry point; pickled mid-episode, it continues."""

import pickle

import numpy as np
import pytest

import hunting_env
from hunting_env import (
    BatchedHunting,
    CentralizedHuntingEnv,
    HuntingConfig,
    SinglePursuerHuntingEnv,
)
from hunting_env.envs.vec_env import HuntingVecEnv

CFG = HuntingConfig(prey_mode="reactive_noisy", max_cycles=60)
SEED = 21


def actions_for(step, n=3):
    rng = np.random.default_rng(1000 + step)
    return rng.uniform(-1, 1, (n, 2)).astype(np.float32)


def reference():
    sim = BatchedHunting(CFG, num_envs=1, seed=SEED)
    observations = [sim.reset()[0]]
    for step in range(CFG.max_cycles):
        observations.append(sim.step(actions_for(step)[None]).obs[0])
    return np.array(observations)


def through_parallel():
    env = hunting_env.parallel_env(config=CFG)
    obs, _ = env.reset(seed=SEED)
    out = [np.stack([obs[a] for a in env.possible_agents])]
    for step in range(CFG.max_cycles):
        obs, *_ = env.step(dict(zip(env.agents, actions_for(step))))
        out.append(np.stack([obs[a] for a in env.possible_agents]))
    return np.array(out)


def through_aec():
    env = hunting_env.env(config=CFG)
    env.reset(seed=SEED)
    out = [np.stack([env.observe(a) for a in env.possible_agents])]
    step = 0
    while env.agents and step < CFG.max_cycles:
        actions = actions_for(step)
        for i, _agent in enumerate(env.possible_agents):
            env.step(actions[i])
        out.append(np.stack([env.observe(a) for a in env.possible_agents]))
        step += 1
    return np.array(out)


def through_centralized():
    env = CentralizedHuntingEnv(config=CFG)
    obs, _ = env.reset(seed=SEED)
    out = [obs.reshape(3, -1)]
    for step in range(CFG.max_cycles):
        obs, *_ = env.step(actions_for(step).reshape(-1))
        out.append(obs.reshape(3, -1))
    return np.array(out)


def through_vec_env():
    venv = HuntingVecEnv(CFG, num_episodes=2)
    venv.seed(SEED - 1)  # episode 1 is seeded SEED
    obs = venv.reset()
    out = [obs[3:6]]
    for step in range(CFG.max_cycles - 1):  # the last step auto-resets; compare up to it
        both = np.concatenate([actions_for(step), actions_for(step)])
        obs, *_ = venv.step(both)
        out.append(obs[3:6])
    return np.array(out)


@pytest.mark.parametrize(
    "route",
    [through_parallel, through_aec, through_centralized, through_vec_env],
    ids=lambda f: f.__name__,
)
def test_every_entry_point_plays_the_same_episode(route):
    expected = reference()
    got = route()
    assert np.array_equal(got, expected[: len(got)])


def test_single_pursuer_view_with_scripted_teammates_matches_the_core():
    def teammates(obs):
        return np.full((obs.shape[0], 2), 0.25)

    env = SinglePursuerHuntingEnv(config=CFG, learner=2, teammate_policy=teammates)
    obs, _ = env.reset(seed=SEED)
    sim = BatchedHunting(CFG, num_envs=1, seed=SEED)
    assert np.array_equal(obs, sim.reset()[0, 2])
    for step in range(20):
        mine = actions_for(step)[2]
        obs, *_ = env.step(mine)
        full = np.array([[0.25, 0.25], [0.25, 0.25], mine])
        assert np.array_equal(obs, sim.step(full[None]).obs[0, 2])


@pytest.mark.parametrize(
    "make", [lambda: CentralizedHuntingEnv(config=CFG), lambda: HuntingVecEnv(CFG, 2)]
)
def test_pickled_mid_episode_continues_the_same_episode(make):
    env = make()
    if isinstance(env, HuntingVecEnv):
        env.seed(3)
        env.reset()
        step = lambda e, k: e.step(np.tile(actions_for(k), (2, 1)))[0]  # noqa: E731
    else:
        env.reset(seed=3)
        step = lambda e, k: e.step(actions_for(k).reshape(-1))[0]  # noqa: E731
    for k in range(15):
        step(env, k)
    twin = pickle.loads(pickle.dumps(env))
    for k in range(15, 40):
        assert np.array_equal(step(env, k), step(twin, k))
