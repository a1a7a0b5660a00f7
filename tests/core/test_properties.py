"""Property-based tests: random valid configurations and random, extreme or adversarial action
sequences never break the environment's promises."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import hunting_env
from hunting_env import INFO_KEYS, PREY_MODES, HuntingConfig
from hunting_env.config import field_names
from hunting_env.core.outputs import EPISODE_INFO_KEYS

configs = st.builds(
    HuntingConfig,
    n_pursuers=st.integers(2, 8),
    dt=st.floats(0.01, 0.5),
    substeps=st.integers(1, 3),
    max_cycles=st.integers(1, 40),
    a_max=st.floats(0.1, 50.0),
    omega_max=st.floats(0.05, 10.0),
    v_min=st.floats(-10.0, 5.0),
    v_max=st.floats(5.5, 40.0),
    r0=st.floats(0.5, 50.0),
    slot_assignment=st.sampled_from(["fixed", "nearest"]),
    slot_offset=st.floats(-10.0, 10.0),
    prey_mode=st.sampled_from(PREY_MODES),
    prey_speed=st.floats(0.0, 30.0),
    prey_k_omega=st.floats(0.0, 5.0),
    prey_omega_max=st.floats(0.0, 5.0),
    prey_turn_rate=st.floats(0.0, 3.0),
    start_distance_min=st.floats(0.0, 30.0),
    capture_tol_r=st.floats(0.01, 5.0),
    capture_tol_beta=st.floats(0.001, 1.0),
    capture_hold_time=st.floats(0.0, 2.0),
    reward_sharing=st.sampled_from(["individual", "team"]),
    obs_distance_clip=st.floats(1.5, 100.0),
)

ADVERSARIAL = {
    "max_turn": lambda rng, n: np.tile([1.0, 1.0], (n, 1)),
    "full_reverse": lambda rng, n: np.tile([-1.0, -1.0], (n, 1)),
    "at_bounds": lambda rng, n: rng.choice([-1.0, 1.0], (n, 2)),
    "far_outside": lambda rng, n: rng.uniform(-1e6, 1e6, (n, 2)),
    "random": lambda rng, n: rng.uniform(-1, 1, (n, 2)),
}


def check_episode(env, actions_of, seed):
    obs, infos = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    while True:
        assert env.state() in env.state_space
        for agent in env.possible_agents:
            if agent in obs:
                assert obs[agent] in env.observation_space(agent)
                keys = EPISODE_INFO_KEYS if agent == env.prey_agent else INFO_KEYS
                assert set(infos[agent]) == set(keys)
                assert all(np.all(np.isfinite(v)) for v in infos[agent].values())
        if not env.agents:
            break
        actions = dict(zip(env.agents, actions_of(rng, len(env.agents))))
        if env.prey_agent:  # the prey turns only: its part of the same action
            actions[env.prey_agent] = actions[env.prey_agent][1:]
        obs, rewards, terms, truncs, infos = env.step(actions)
        assert all(np.isfinite(r) for r in rewards.values())
        assert set(rewards) == set(terms) == set(truncs) == set(obs) == set(infos)
        ended = {a for a in terms if terms[a] or truncs[a]}
        assert ended in (set(), set(terms))  # all pursuers end together
        assert env.agents == ([] if ended else list(terms))
        speeds = env.sim.state.pursuers[0, :, 3]
        cfg = env.config
        assert (speeds >= cfg.v_min - 1e-9).all() and (speeds <= cfg.v_max + 1e-9).all()
        headings = env.sim.state.bodies[0, :, 2]
        assert (headings > -np.pi - 1e-12).all() and (headings <= np.pi + 1e-12).all()


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cfg=configs, style=st.sampled_from(sorted(ADVERSARIAL)), seed=st.integers(0, 2**31))
def test_random_configs_and_actions_keep_every_promise(cfg, style, seed):
    check_episode(hunting_env.parallel_env(config=cfg), ADVERSARIAL[style], seed)


@settings(max_examples=30, deadline=None)
@given(cfg=configs, seed=st.integers(0, 2**31))
def test_numpy_backend_keeps_every_promise_too(cfg, seed):
    env = hunting_env.parallel_env(config=cfg)
    env.sim = hunting_env.BatchedHunting(cfg, num_envs=1, backend="numpy")
    check_episode(env, ADVERSARIAL["at_bounds"], seed)


NUMERIC_BOUNDS = {
    "n_pursuers": (1, 33),
    "substeps": (0, 1001),
    "max_cycles": (0, None),
    "dt": (0.0, 10.5),
    "a_max": (0.0, 2e6),
    "omega_max": (0.0, 2e6),
    "r0": (0.0, 2e6),
    "capture_tol_r": (0.0, 2e6),
    "capture_tol_beta": (0.0, 3.2),
    "obs_distance_clip": (1.0, 2e6),
    "start_distance_min": (-1.0, None),
    "prey_k_omega": (-0.1, 2e6),
    "prey_turn_switch_rate": (-0.1, None),
    "prey_speed": (-0.1, 2e4),
    "prey_omega_max": (-0.1, 2e6),
    "prey_turn_rate": (-0.1, 2e6),
    "prey_a_max": (-0.1, 2e6),
    "prey_v_max": (-0.1, 2e4),
    "prey_obs_nearest": (0, 33),
    "capture_hold_time": (-0.1, 2e9),
    "reward_error_weight": (-0.1, None),
    "reward_precision_weight": (-0.1, None),
    "reward_control_weight": (-0.1, None),
    "capture_bonus": (-0.1, None),
    "obstacle_count": (-1, 65),
    "obs_obstacles": (-1, 17),
    "sensing_delay": (-1, 101),
    "obs_last_actions": (-1, 17),
    "obs_history": (-1, 17),
    "sensing_delay_max": (-1, 101),
    "obstacle_radius_min": (0.0, 2e6),
    "obstacle_radius_max": (1.0, 2e6),
    "obstacle_spread": (0.0, 2e6),
    "obstacle_sensing_range": (0.0, 2e6),
    "comm_radius": (0.0, 2e6),
    "arena_half_width": (-0.1, 2e6),
    "robot_radius": (-0.1, 2e6),
    "prey_avoid_range": (-0.1, 2e6),
    "reward_collision_weight": (-0.1, None),
    "shaping_weight": (-0.1, None),
    "slot_weight": (-0.1, None),
    "capture_reward": (-0.1, None),
    "contact_weight": (-0.1, None),
    "sensing_dropout": (-0.1, 1.0),
    "sensing_dropout_max": (-0.1, 1.0),
}


@pytest.mark.parametrize("field", sorted(NUMERIC_BOUNDS))
def test_every_numeric_field_refuses_values_past_its_bounds(field):
    low, high = NUMERIC_BOUNDS[field]
    for bad in [low, high, float("nan"), float("inf"), "3"]:
        if bad is None:
            continue
        with pytest.raises(ValueError, match=f"HuntingConfig.{field}="):
            HuntingConfig(**{field: bad})


def test_every_field_is_covered_by_a_bound_or_a_choice():
    choices = {
        "slot_assignment",
        "prey_mode",
        "start",
        "reward_sharing",
        "reward_version",
        "obs_version",
        "prey_action",
        "prey_obs_version",
        "terminate_on_capture",
        "comm_graph",
    }
    special = {
        "sensing_noise",
        "v_min",
        "v_max",
        "slot_offset",
        "start_distance_max",
        "initial_pursuers",
        "initial_prey",
    }
    assert field_names() == set(NUMERIC_BOUNDS) | choices | special
