"""Past observations (``obs_history``): named fields, their bounds, and their closed form on
both backends: ``PAST_j`` is what the pursuer observed ``j`` steps before, and an episode's
first observation before it has ``j`` of them."""

import numpy as np
import pytest

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.observe.observation import (
    OBS_DIM,
    measured_fields,
    obs_fields,
    observation_bounds,
    observed_by,
)
from hunting_env.training.runs.record import observation_settings


def test_the_past_observations_are_named_fields_with_the_present_bounds():
    cfg = HuntingConfig(obs_history=2, obs_last_actions=1, obs_obstacles=1, obstacle_count=2)
    measured = measured_fields(cfg)
    fields = obs_fields(cfg)
    past = [f"PAST_{j}_{name}" for j in (1, 2) for name in measured]
    assert fields == (*measured, *past, "LAST_ACTION_0_ACCEL", "LAST_ACTION_0_TURN")
    low, high = observation_bounds(cfg)
    m = len(measured)
    for j in (1, 2):
        assert np.array_equal(low[j * m : (j + 1) * m], low[:m])
        assert np.array_equal(high[j * m : (j + 1) * m], high[:m])
    assert HuntingConfig().obs_history == 0 and obs_fields(HuntingConfig()) == measured_fields(
        HuntingConfig()
    )
    with pytest.raises(ValueError, match="obs_history=17 is invalid"):
        HuntingConfig(obs_history=17)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
@pytest.mark.parametrize("delay", [0, 1])
def test_each_past_observation_is_the_one_observed_that_many_steps_before(backend, delay):
    k, batch = 3, 3
    cfg = HuntingConfig(obs_history=k, sensing_delay=delay, max_cycles=4, prey_mode="reactive")
    sim = BatchedHunting(cfg, num_envs=batch, seed=5, autoreset=True, backend=backend)
    obs = sim.reset()
    # what each slot's episode observed at its last k steps, the latest first
    seen = [[obs[b, :, :OBS_DIM].copy()] * k for b in range(batch)]
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(11):
        out = sim.step(rng.uniform(-1, 1, (batch, 3, 2)))
        done = out.terminated | out.truncated
        for b in range(batch):
            last = out.final_obs[b] if done[b] else out.obs[b]
            for j in range(1, k + 1):
                assert np.array_equal(last[:, j * OBS_DIM : (j + 1) * OBS_DIM], seen[b][j - 1])
            seen[b] = [last[:, :OBS_DIM].copy()] + seen[b][:-1]
            if done[b]:  # a new episode: its first observation stands for its past
                ends += 1
                first = out.obs[b, :, :OBS_DIM]
                for j in range(1, k + 1):
                    assert np.array_equal(out.obs[b, :, j * OBS_DIM : (j + 1) * OBS_DIM], first)
                seen[b] = [first.copy()] * k
    assert ends >= batch  # auto-resets were crossed


def test_an_episode_remembers_the_same_alone_and_in_slot_4_of_6():
    cfg = HuntingConfig(obs_history=2, sensing_dropout=0.3, sensing_noise={"ERR_R": 0.05})
    alone = BatchedHunting(cfg, num_envs=1, seed=[11])
    batch = BatchedHunting(cfg, num_envs=6, seed=[1, 2, 3, 4, 11, 6])
    a, b = alone.reset(), batch.reset()
    assert np.array_equal(a[0], b[4])
    rng = np.random.default_rng(3)
    for _ in range(20):
        actions = rng.uniform(-1, 1, (6, 3, 2))
        a = alone.step(actions[4:5]).obs
        b = batch.step(actions).obs
        assert np.array_equal(a[0], b[4])


def test_the_pettingzoo_space_holds_every_observation_with_history():
    env = hunting_env.parallel_env(obs_history=2, obs_version=1, max_cycles=30)
    obs, _ = env.reset(seed=0)
    space = env.observation_space("pursuer_0")
    assert space.shape == (3 * 19,)
    while env.agents:
        assert all(space.contains(o) for o in obs.values())
        obs, *_ = env.step({a: env.action_space(a).sample() for a in env.agents})


def test_a_run_trained_with_history_is_played_with_it():
    settings = observation_settings({"obs_version": 1, "obs_history": 2})
    assert settings["obs_history"] == 2
    assert observation_settings({})["obs_history"] == 0  # runs from before the option

    class Policy:
        observation_settings = settings

    assert observed_by(Policy(), HuntingConfig()).obs_history == 2
