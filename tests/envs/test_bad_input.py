"""Bad input raises a ValueError that names what was wrong and what is allowed."""

import numpy as np
import pytest

import hunting_env


@pytest.fixture
def env():
    env = hunting_env.parallel_env()
    env.reset(seed=0)
    return env


def good(env):
    return {a: np.zeros(2, dtype=np.float32) for a in env.agents}


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_action_names_the_agent(env, bad):
    actions = good(env)
    actions["pursuer_1"] = np.array([0.0, bad])
    with pytest.raises(ValueError, match=r"action for 'pursuer_1' is \[0.0, .*finite"):
        env.step(actions)


@pytest.mark.parametrize(
    ("value", "fragment"),
    [
        (np.zeros(3), r"shape \(3,\); allowed: \(2,\)"),
        (np.zeros((2, 1)), r"shape \(2, 1\)"),
        (0.5, r"shape \(\); allowed"),
        ("ab", "dtype <U2"),
        ([True, False], "dtype bool"),
        ([[1, 2], [3]], "cannot be read as numbers"),
        (None, "dtype object"),
    ],
)
def test_malformed_action(env, value, fragment):
    actions = good(env)
    actions["pursuer_0"] = value
    with pytest.raises(ValueError, match=fragment):
        env.step(actions)


@pytest.mark.parametrize(
    "value", [[0.1, -0.2], (1, 0), np.array([1, -1], dtype=np.int64), np.array([0.5, 0.5])]
)
def test_lists_ints_and_float64_are_accepted(env, value):
    actions = good(env)
    actions["pursuer_2"] = value
    env.step(actions)


def test_out_of_range_actions_are_clipped(env):
    twin = hunting_env.parallel_env()
    twin.reset(seed=0)
    big = env.step({a: np.array([7.0, -9.0]) for a in env.agents})
    unit = twin.step({a: np.array([1.0, -1.0]) for a in twin.agents})
    for agent in env.possible_agents:
        assert np.array_equal(big[0][agent], unit[0][agent])


def test_unknown_missing_and_non_dict(env):
    with pytest.raises(ValueError, match="unknown agent 'prey_0'; agents are"):
        env.step({**good(env), "prey_0": np.zeros(2)})
    actions = good(env)
    del actions["pursuer_2"]
    with pytest.raises(ValueError, match=r"no action for agent\(s\) \['pursuer_2'\]"):
        env.step(actions)
    with pytest.raises(ValueError, match="must be a dict"):
        env.step([np.zeros(2)] * 3)


def test_stepping_after_the_end(env):
    env = hunting_env.parallel_env(max_cycles=2)
    env.reset(seed=0)
    env.step(good(env))
    env.step(good(env))
    assert env.agents == []
    with pytest.raises(ValueError, match="episode has ended.*reset"):
        env.step({})
    with pytest.raises(ValueError, match="'pursuer_0' has finished"):
        env.step({"pursuer_0": np.zeros(2)})


def test_invalid_construction():
    with pytest.raises(ValueError, match="unknown HuntingConfig field.*'speeed'"):
        hunting_env.parallel_env(speeed=3)
    with pytest.raises(ValueError, match="n_pursuers=1"):
        hunting_env.parallel_env(n_pursuers=1)
    with pytest.raises(ValueError, match="render_mode='ansi'"):
        hunting_env.parallel_env(render_mode="ansi")
    with pytest.raises(ValueError, match="either config or scenario"):
        hunting_env.parallel_env(config=hunting_env.HuntingConfig(), scenario="straight")
    with pytest.raises(ValueError, match="unknown scenario"):
        hunting_env.parallel_env(scenario="nowhere")


def test_unknown_reset_options_warn_with_what_is_known(env):
    with pytest.warns(UserWarning, match=r"reset options \['colour'\] are not used"):
        env.reset(options={"colour": "red"})


def test_state_and_render_before_reset():
    env = hunting_env.parallel_env(render_mode="rgb_array")
    with pytest.raises(RuntimeError, match="before reset"):
        env.state()
    with pytest.raises(RuntimeError, match="before reset"):
        env.render()
