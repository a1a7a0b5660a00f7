"""Defects outside users met: arrays the caller owns, seeds, messages before reset, masked and
float32 actions."""

import re

import gymnasium as gym
import numpy as np
import pytest

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.envs.vec_env import HuntingVecEnv


def test_mutating_returned_observations_changes_nothing():
    env = hunting_env.parallel_env()
    obs, _ = env.reset(seed=0)
    before = env.state().copy()
    obs["pursuer_0"][:] = 1234.0
    assert np.array_equal(env.state(), before)
    zero = {a: np.zeros(2) for a in env.agents}
    obs, *_ = env.step(zero)
    state = env.state().copy()
    for value in obs.values():
        value[:] = -77.0
    assert np.array_equal(env.state(), state) and env.state_space.contains(env.state())

    aec = hunting_env.env()
    aec.reset(seed=0)
    seen = aec.observe("pursuer_1")
    seen[:] = 99.0
    assert not np.array_equal(aec.observe("pursuer_1"), seen)

    central = gym.make("hunting_env/HuntingCentralized-v1").unwrapped
    first, _ = central.reset(seed=0)
    first[:] = 5.0
    assert not np.array_equal(central.sim.observations()[0].reshape(-1), first)

    venv = HuntingVecEnv(num_episodes=2)
    got = venv.reset()
    got[:] = 3.0
    assert not np.array_equal(venv.sim.observations().reshape(-1, 12), got)


@pytest.mark.parametrize("seed", [3.0, True, "3", 3.7, -1, [1.5]])
def test_seeds_that_are_not_non_negative_integers_are_refused(seed):
    env = hunting_env.parallel_env()
    with pytest.raises(ValueError, match="seed="):
        env.reset(seed=seed)
    if not isinstance(seed, list):
        with pytest.raises(ValueError, match="seed="):
            HuntingVecEnv(num_episodes=1).seed(seed)


def test_numpy_integer_seeds_are_seeds():
    env = hunting_env.parallel_env()
    a, _ = env.reset(seed=np.int64(4))
    b, _ = env.reset(seed=4)
    assert all(np.array_equal(a[k], b[k]) for k in a)


def test_step_before_reset_says_so():
    with pytest.raises(RuntimeError, match="call reset\\(\\) first"):
        hunting_env.parallel_env().step({"pursuer_0": np.zeros(2)})


def test_masked_actions_are_refused():
    env = hunting_env.parallel_env()
    env.reset(seed=0)
    masked = np.ma.masked_array([0.5, 0.5], mask=[True, False])
    with pytest.raises(ValueError, match="masked array"):
        env.step({a: masked for a in env.agents})
    venv = HuntingVecEnv(num_episodes=1)
    venv.reset()
    with pytest.raises(ValueError, match="masked array"):
        venv.step(np.ma.masked_array(np.zeros((3, 2)), mask=False))


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_results_do_not_depend_on_the_action_dtype(backend):
    runs = []
    for dtype in (np.float32, np.float64):
        sim = BatchedHunting(
            HuntingConfig(prey_mode="reactive"), num_envs=2, seed=1, backend=backend
        )
        sim.reset()
        rng = np.random.default_rng(0)
        for _ in range(200):
            sim.step(rng.uniform(-1, 1, (2, 3, 2)).astype(np.float32).astype(dtype))
        runs.append(sim.state.bodies.copy())
    assert np.array_equal(runs[0], runs[1])


def test_numpy_scalars_are_accepted_as_config_values():
    cfg = HuntingConfig(n_pursuers=np.int64(4), dt=np.float64(0.05), obs_version=np.int64(1))
    assert (cfg.n_pursuers, cfg.dt, cfg.obs_version) == (4, 0.05, 1)
    assert type(cfg.n_pursuers) is int
    assert len(hunting_env.parallel_env(config=cfg).possible_agents) == 4


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"prey_speed": 1e308}, "prey_speed"),
        ({"obs_distance_clip": 1e308}, "obs_distance_clip"),
        ({"dt": 5e-324}, "dt"),
        ({"dt": 1e-300}, "dt"),
        ({"capture_hold_time": 1e20}, "capture_hold_time"),
        ({"v_max": 1e300}, "v_max"),
    ],
)
def test_what_cannot_be_simulated_is_refused(changes, field):
    with pytest.raises(ValueError, match=f"HuntingConfig.{field}="):
        HuntingConfig(**changes)


def test_the_largest_accepted_values_simulate_on_both_backends():
    cfg = HuntingConfig(capture_hold_time=1e9, prey_speed=1e4, v_max=1e4, obs_distance_clip=1e6)
    for backend in ("numpy", "numba"):
        sim = BatchedHunting(cfg, num_envs=2, seed=0, backend=backend)
        obs = sim.reset()
        for _ in range(20):
            out = sim.step(np.ones((2, 3, 2)))
        assert np.isfinite(out.obs).all() and np.isfinite(out.rewards).all()
        assert (out.obs >= sim.obs_low).all() and (out.obs <= sim.obs_high).all()
        assert obs.shape == out.obs.shape


def test_unknown_config_names_give_the_allowed_ones():
    with pytest.raises(ValueError, match="unknown HuntingConfig field.*'bogus'.*allowed"):
        HuntingConfig(bogus=1)
    with pytest.raises(ValueError, match="'n_pursuer'.*allowed.*'n_pursuers'"):
        HuntingConfig.from_scenario("straight", n_pursuer=4)


def test_times_print_as_they_read():
    env = hunting_env.parallel_env(max_cycles=300)
    env.reset(seed=0)
    for _ in range(254):
        *_, infos = env.step({a: np.zeros(2) for a in env.agents})
    assert repr(infos["pursuer_0"]["time"]) == "25.4"


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_the_core_refuses_what_it_cannot_step_alike_on_both_backends(backend):
    sim = BatchedHunting(HuntingConfig(), num_envs=2, seed=0, backend=backend)
    with pytest.raises(RuntimeError, match="call reset\\(\\) first"):
        sim.step(np.zeros((2, 3, 2)))
    sim.reset()
    for shape in [(3, 2), (2, 3, 3), (1, 3, 2), (2, 2, 2)]:
        with pytest.raises(ValueError, match=re.escape(f"shape {shape}; allowed: (2, 3, 2)")):
            sim.step(np.zeros(shape))
    with pytest.raises(ValueError, match="names slots \\[5\\]; allowed: 0..1"):
        sim.reset(indices=[5])
    limits = sim.cfg.body_limits  # every body's (a_max, omega_max, v_min, v_max)
    with pytest.raises(ValueError, match="read-only"):
        limits[0, 2] = -50.0


@pytest.mark.parametrize("old, new", [("reactive", "straight"), ("straight", "reactive_noisy")])
def test_a_new_prey_mode_reaches_each_episode_at_its_next_reset_on_both_backends(old, new):
    runs = {}
    for backend in ("numpy", "numba"):
        venv = HuntingVecEnv(
            HuntingConfig(prey_mode=old, max_cycles=60), num_episodes=2, backend=backend
        )
        venv.seed(4)
        venv.reset()
        zeros = np.zeros((venv.num_envs, 2), dtype=np.float32)
        for _ in range(20):
            venv.step(zeros)
        venv.set_attr("prey_mode", new)
        turns = []
        for _ in range(60):  # runs past max_cycles, so every episode resets into the new mode
            venv.step(zeros)
            turns.append(venv.sims[0].state.controls[:, -1, 1].copy())
        runs[backend] = (venv.sims[0].state.bodies.copy(), np.array(turns), venv.sims[0].state)
    (numpy_bodies, numpy_turns, numpy_state), (numba_bodies, numba_turns, _) = runs.values()
    assert np.allclose(numpy_bodies, numba_bodies, atol=1e-9)
    assert np.allclose(numpy_turns, numba_turns, atol=1e-12)
    # before the reset at step 60 the episodes still steer as `old`; after it, as `new`
    codes = hunting_env.model.prey.prey_behaviour_names()
    assert (numpy_state.prey_mode == codes.index(new)).all()
    before, after = numpy_turns[:39], numpy_turns[41:]
    assert (np.abs(before).max() > 0) == (old != "straight")
    assert (np.abs(after).max() > 0) == (new != "straight")


@pytest.mark.parametrize("count", [10**7, 2**18 + 1, 0])
def test_a_batch_too_large_to_set_up_is_refused_at_once(count):
    from hunting_env.core.batched import MAX_NUM_ENVS

    with pytest.raises(ValueError, match=f"allowed: an integer from 1 to {MAX_NUM_ENVS:,}"):
        BatchedHunting(HuntingConfig(), num_envs=count)
    with pytest.raises(ValueError, match="num_envs="):
        HuntingVecEnv(num_episodes=count)  # checked before any episode is built


def nan_team(obs):
    return np.full(obs.shape[:-1] + (2,), np.nan)


def test_a_team_policys_nan_is_refused_where_the_prey_learns():
    env = HuntingVecEnv(scenario="reactive", num_episodes=2, learner="prey", pursuers=nan_team)
    env.reset()
    with pytest.raises(ValueError, match="pursuer team's actions contain a non-finite value"):
        env.step(np.zeros((2, 1)))


@pytest.mark.parametrize("wrong", [nan_team, lambda obs: np.full(obs.shape[:-1] + (2,), "a")])
def test_play_refuses_a_policys_nan_or_strings_as_the_environments_do(wrong):
    from hunting_env.paper.episodes import play

    with pytest.raises(ValueError, match="the policy's actions (contain a non-finite|have dtype)"):
        play(HuntingConfig.from_scenario("reactive"), wrong, episodes=2)


def test_a_refused_set_attr_changes_no_configuration():
    delayed = HuntingConfig(sensing_delay=2, sensing_delay_max=4)
    env = HuntingVecEnv([delayed, HuntingConfig()])
    env.reset()
    with pytest.raises(ValueError, match="the longest sensing delay"):
        env.set_attr("sensing_delay", 3)
    assert [sim.cfg.sensing_delay for sim in env.sims] == [2, 0]
    assert env.get_attr("sensing_delay") == [2] * 3 + [0] * 3


def test_a_refused_reconfigure_of_the_torchrl_env_changes_no_core():
    pytest.importorskip("torchrl")
    from hunting_env.envs.torchrl_env import HuntingTorchRLEnv

    delayed = HuntingConfig(sensing_delay=2, sensing_delay_max=4)
    env = HuntingTorchRLEnv([delayed, HuntingConfig()], num_envs=2)
    changed = [c.replace(sensing_delay=3) for c in env.configs[:1]]
    with pytest.raises(ValueError, match="the longest sensing delay"):
        env.reconfigure([*changed, env.configs[1].replace(sensing_delay=3, sensing_delay_max=3)])
    assert [core.cfg.sensing_delay for core in env.cores] == [2, 0]


@pytest.mark.parametrize("field, value", [("obs_history", 2), ("obs_last_actions", 2)])
def test_a_refused_reconfigure_names_the_field(field, value):
    sim = BatchedHunting(HuntingConfig(obs_version=1), num_envs=1)
    with pytest.raises(ValueError, match=f"the observed fields \\(through {field}\\)"):
        sim.reconfigure(sim.cfg.replace(**{field: value}))


def test_a_team_pool_larger_than_the_episodes_is_refused():
    from hunting_env.envs.vec_env import PreyVecEnv

    with pytest.raises(ValueError, match="members 2-2 would never play"):
        gym.make("hunting_env/HuntingPrey-v1", pursuers="cooperative,random")
    with pytest.raises(ValueError, match="members 2-2 would never play"):
        PreyVecEnv(scenario="reactive", num_episodes=1, pursuers="cooperative,random")
    assert PreyVecEnv(scenario="reactive", num_episodes=2, pursuers="cooperative,random")
