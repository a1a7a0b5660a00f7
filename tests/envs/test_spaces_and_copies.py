"""Declared spaces match what is returned, for every configuration; copies behave."""

import copy
import pickle

import numpy as np
import pytest

import hunting_env
from hunting_env import INFO_KEYS, PREY_MODES
from hunting_env.core.outputs import EPISODE_INFO_KEYS
from hunting_env.observe.observation import OBS_DIM, OBS_FIELDS

SWEEP = [
    {"n_pursuers": n, "prey_mode": mode, "slot_assignment": slots, "reward_sharing": sharing}
    for n in (2, 4, 8)
    for mode in PREY_MODES
    for slots in ("fixed", "nearest")
    for sharing in ("individual", "team")
]


@pytest.mark.parametrize("kwargs", SWEEP, ids=["-".join(map(str, k.values())) for k in SWEEP])
def test_returned_data_lies_in_declared_spaces(kwargs):
    env = hunting_env.parallel_env(max_cycles=60, **kwargs)
    obs, infos = env.reset(seed=1)
    keys = None
    rng = np.random.default_rng(3)
    while True:
        assert env.state() in env.state_space
        for agent, value in obs.items():
            space = env.observation_space(agent)
            prey = agent == "prey_0"
            dim = 2 + 7 * kwargs["n_pursuers"] if prey else OBS_DIM
            assert value.dtype == np.float32 and value.shape == (dim,)
            assert value in space, (agent, value, space)
            assert set(infos[agent]) == set(EPISODE_INFO_KEYS if prey else INFO_KEYS)
            assert all(np.isfinite(v) for v in infos[agent].values())
        if keys is None:
            keys = {a: set(i) for a, i in infos.items()}
        assert {a: set(i) for a, i in infos.items()} == keys
        if not env.agents:
            break
        actions = {a: rng.uniform(-1.5, 1.5, env.action_space(a).shape) for a in env.agents}
        obs, rewards, terms, truncs, infos = env.step(actions)
        assert all(np.isfinite(r) and isinstance(r, float) for r in rewards.values())
        assert set(terms) == set(truncs) == set(rewards) == set(obs)


def test_observation_layout_is_named():
    assert len(OBS_FIELDS) == OBS_DIM == 12
    from hunting_env.observe import observation

    assert [getattr(observation, name) for name in OBS_FIELDS] == list(range(OBS_DIM))


def test_spaces_are_cached():
    env = hunting_env.parallel_env()
    assert env.observation_space("pursuer_1") is env.observation_space("pursuer_1")
    assert env.action_space("pursuer_1") is env.action_space("pursuer_1")
    with pytest.raises(ValueError, match="unknown agent 'pursuer_9'"):
        env.observation_space("pursuer_9")


@pytest.mark.parametrize("copier", [copy.deepcopy, lambda e: pickle.loads(pickle.dumps(e))])
def test_copies_continue_the_same_episode(copier):
    env = hunting_env.parallel_env(prey_mode="mixed", render_mode="rgb_array")
    env.reset(seed=5)
    env.render()
    actions = {a: np.array([0.3, -0.2]) for a in env.agents}
    for _ in range(10):
        env.step(actions)
    twin = copier(env)
    for _ in range(20):
        a, b = env.step(actions), twin.step(actions)
        for agent in env.possible_agents:
            assert np.array_equal(a[0][agent], b[0][agent])
            assert a[1][agent] == b[1][agent]
    assert twin.render().shape == env.render().shape


def test_far_away_and_on_top_stay_finite_and_bounded():
    cfg = hunting_env.HuntingConfig(
        start="fixed",
        initial_pursuers=((0.0, 0.0, 0.0, 0.0), (4000.0, -3000.0, 1.0, 0.0), (1e-9, 0.0, 2.0, 0.0)),
        initial_prey=(0.0, 0.0, 0.5),
    )
    env = hunting_env.parallel_env(config=cfg, max_cycles=50)
    obs, _ = env.reset(seed=0)
    while env.agents:
        for agent, value in obs.items():
            assert value in env.observation_space(agent)
        obs, rewards, *_ = env.step({a: np.array([1.0, 1.0]) for a in env.agents})
        assert all(np.isfinite(list(rewards.values())))
