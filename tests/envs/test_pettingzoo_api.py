"""PettingZoo's own test suite over several team sizes and every prey behaviour."""

import functools
import types

import numpy as np
import pytest
from pettingzoo.test import (
    api_test,
    max_cycles_test,
    parallel_api_test,
    render_test,
    seed_test,
    state_test,
)
from pettingzoo.utils.conversions import parallel_to_aec

import hunting_env
from hunting_env import PREY_MODES, hunting_v0

CONFIGS = [(n, mode) for n in (2, 3, 6) for mode in PREY_MODES]
IDS = [f"n{n}-{mode}" for n, mode in CONFIGS]


@pytest.mark.parametrize(("n", "mode"), CONFIGS, ids=IDS)
def test_parallel_api(n, mode):
    env = hunting_env.parallel_env(n_pursuers=n, prey_mode=mode, max_cycles=200)
    parallel_api_test(env, num_cycles=300)


@pytest.mark.parametrize(("n", "mode"), CONFIGS, ids=IDS)
def test_aec_api(n, mode):
    env = parallel_to_aec(hunting_env.parallel_env(n_pursuers=n, prey_mode=mode, max_cycles=100))
    api_test(env, num_cycles=150)


@pytest.mark.parametrize(("n", "mode"), CONFIGS, ids=IDS)
def test_seed_through_aec(n, mode):
    seed_test(functools.partial(hunting_env.env, n_pursuers=n, prey_mode=mode), num_cycles=100)


@pytest.mark.parametrize(("n", "mode"), CONFIGS, ids=IDS)
def test_same_seed_same_multistep_rollout(n, mode):
    """Two instances, one seed, one action sequence: identical episodes bit for bit
    (PettingZoo's parallel_seed_test checks a single step only)."""
    envs = [
        hunting_env.parallel_env(n_pursuers=n, prey_mode=mode, max_cycles=150) for _ in range(2)
    ]
    first = [env.reset(seed=42) for env in envs]
    assert all(np.array_equal(first[0][0][a], first[1][0][a]) for a in envs[0].agents)
    rng = np.random.default_rng(0)
    steps = 0
    while envs[0].agents:
        actions = {
            a: rng.uniform(-1, 1, envs[0].action_space(a).shape).astype(np.float32)
            for a in envs[0].agents
        }
        out = [env.step(actions) for env in envs]
        for agent in actions:
            assert np.array_equal(out[0][0][agent], out[1][0][agent])
            assert out[0][1][agent] == out[1][1][agent]
            assert out[0][4][agent] == out[1][4][agent]
        assert out[0][2] == out[1][2] and out[0][3] == out[1][3]
        steps += 1
    assert envs[1].agents == [] and steps == 150
    # a different seed gives a different episode
    other = hunting_env.parallel_env(n_pursuers=n, prey_mode=mode).reset(seed=43)[0]
    assert not np.array_equal(other["pursuer_0"], first[0][0]["pursuer_0"])


def _with_prey_agent(module):
    """``module``'s two constructors with the prey as an agent (``prey_0``)."""
    return types.SimpleNamespace(
        parallel_env=functools.partial(module.parallel_env, prey_mode="agent"),
        env=functools.partial(module.env, prey_mode="agent"),
    )


@pytest.mark.parametrize("prey_agent", [False, True], ids=["scripted", "prey_agent"])
def test_max_cycles(prey_agent):
    max_cycles_test(_with_prey_agent(hunting_v0) if prey_agent else hunting_v0)


@pytest.mark.parametrize("prey_mode", ["reactive", "agent"])
def test_render_headless(prey_mode):
    render_test(functools.partial(hunting_env.env, max_cycles=50, prey_mode=prey_mode))


@pytest.mark.parametrize("n", [2, 3, 6])
@pytest.mark.parametrize("prey_mode", ["reactive", "agent"])
def test_state(n, prey_mode):
    state_test(
        hunting_env.env(n_pursuers=n, prey_mode=prey_mode),
        hunting_env.parallel_env(n_pursuers=n, prey_mode=prey_mode),
    )


def test_module_shim_and_metadata():
    env = hunting_v0.parallel_env()
    assert env.metadata["name"] == "hunting_v0"
    assert env.metadata["is_parallelizable"] is True
    assert set(env.metadata["render_modes"]) == {"human", "rgb_array"}
    assert env.metadata["render_fps"] == 10
    assert env.possible_agents == ["pursuer_0", "pursuer_1", "pursuer_2"]
    assert hunting_v0.env().possible_agents == env.possible_agents
    with_prey = hunting_v0.parallel_env(prey_mode="agent")
    assert with_prey.possible_agents == [*env.possible_agents, "prey_0"]
