"""Each part of the model has a numpy form and, beside it, the scalar form the compiled step
calls: here each pair is checked equal on random inputs (the compiled step as a whole is
checked against the numpy path in test_kernels.py)."""

import math

import numpy as np
import pytest

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.model import comm, noise, prey, relative, reward, sim, world
from hunting_env.model.dynamics import (
    clip_one,
    integrate_unicycle,
    integrate_unicycle_one,
    wrap_angle,
    wrap_angle_one,
)
from hunting_env.observe import observation, world_observation

RNG = np.random.default_rng(12)


def _bodies(n, batch=64):
    bodies = np.empty((batch, n + 1, 4))
    bodies[..., :2] = RNG.uniform(-60, 60, (batch, n + 1, 2))
    bodies[..., 2] = RNG.uniform(-np.pi, np.pi, (batch, n + 1))
    bodies[..., 3] = RNG.uniform(0, 20, (batch, n + 1))
    return bodies


def test_angles_and_clipping():
    angles = RNG.uniform(-20, 20, 500)
    assert np.allclose([wrap_angle_one(a) for a in angles], wrap_angle(angles), atol=1e-12)
    values = RNG.uniform(-3, 3, 100)
    assert [clip_one(v, -1.0, 1.0) for v in values] == list(np.clip(values, -1.0, 1.0))


def test_dynamics_integrate_one_body_as_the_batch_does():
    state = _bodies(1, 200)[:, 0]
    accel, omega = RNG.uniform(-10, 10, 200), RNG.uniform(-3, 3, 200)
    batch, effective = integrate_unicycle(state, accel, omega, 0.1, 0.0, 20.0)
    for k in range(200):
        x, y, th, v, a_eff, cos_t, sin_t = integrate_unicycle_one(
            *state[k], accel[k], omega[k], 0.1, 0.0, 20.0
        )
        assert np.allclose((x, y, th, v, a_eff), (*batch[k], effective[k]), atol=1e-10)
        assert math.isclose(cos_t, math.cos(th), abs_tol=1e-12)
        assert math.isclose(sin_t, math.sin(th), abs_tol=1e-12)


def test_noise_is_the_same_hash():
    keys = RNG.integers(0, 2**63, 50, dtype=np.uint64)
    counters = RNG.integers(0, 10**6, 50)
    for stream in (0, 1):
        batch = noise.counter_uniform(keys, counters, stream)
        one = [noise.counter_uniform_one(k, c, stream) for k, c in zip(keys, counters)]
        assert np.array_equal(batch, one)


@pytest.mark.parametrize("mode", [*range(4), prey.AGENT_CODE])
def test_prey_steers_alike(mode):
    n = 4
    bodies = _bodies(n)
    turn = RNG.uniform(-0.5, 0.5, len(bodies))
    agent_turn = RNG.uniform(-2.0, 2.0, len(bodies))  # beyond the bound of 1: clipped
    codes = np.full(len(bodies), mode)
    batch = prey.prey_turn_rate(
        bodies[:, :n], bodies[:, n], codes, turn, 1.0, 1.0, frozenset({mode}), agent_turn
    )
    one = [
        prey.prey_turn_rate_one(b, n, mode, t, a, 1.0, 1.0)
        for b, t, a in zip(bodies, turn, agent_turn)
    ]
    assert np.allclose(batch, one, atol=1e-12)
    if mode == prey.AGENT_CODE:
        assert np.array_equal(batch, np.clip(agent_turn, -1.0, 1.0))


@pytest.mark.parametrize("mode", [*range(4), prey.AGENT_CODE])
def test_the_random_turn_is_redrawn_alike(mode):
    keys = RNG.integers(0, 2**63, 200, dtype=np.uint64)
    steps = RNG.integers(0, 1000, 200)
    turn = RNG.uniform(-0.5, 0.5, 200)
    redrawn = prey.update_random_turn(
        turn, noise.counter_uniform(keys, steps, 0), noise.counter_uniform(keys, steps, 1), 0.3, 0.5
    )
    expected = redrawn if mode in prey.random_turn_codes() else turn
    one = [prey.random_turn_one(t, mode, k, s, 0.3, 0.5) for t, k, s in zip(turn, keys, steps)]
    assert np.array_equal(expected, one)


def test_relative_kinematics_and_errors_alike():
    n = 3
    bodies = _bodies(n)
    batch = relative.relative_kinematics(bodies[:, :n], bodies[:, n])
    slots = RNG.uniform(-np.pi, np.pi, (len(bodies), n))
    err_r, err_beta = relative.formation_errors(batch, slots, 10.0)
    for b, body in enumerate(bodies):
        px, py, pth, pv = body[n]
        for i in range(n):
            x, y, th, v = body[i]
            out = relative.relative_kinematics_one(
                px, py, math.cos(pth), math.sin(pth), pv, x, y, th, v, math.cos(th), math.sin(th)
            )
            expected = [getattr(batch, f)[b, i] for f in batch._fields]
            assert np.allclose(out[:6], expected, atol=1e-9)
            assert np.allclose(out[6:], (math.cos(expected[5]), math.sin(expected[5])), atol=1e-9)
            errors = relative.formation_errors_one(out[0], out[1], slots[b, i], 10.0)
            assert np.allclose(errors, (err_r[b, i], err_beta[b, i]), atol=1e-9)


def _measurement(cfg, batch=64):
    n = cfg.n_pursuers
    bodies = _bodies(n, batch)
    rel = relative.relative_kinematics(bodies[:, :n], bodies[:, n])
    slots = RNG.uniform(-np.pi, np.pi, (batch, n))
    err_r, err_beta = relative.formation_errors(rel, slots, cfg.r0)
    # some pursuers close to their slots, so that the tolerance test goes both ways
    err_r[::2] *= 1e-2
    err_beta[::2] *= 1e-2
    return bodies, sim.Measurement(rel, err_r, err_beta)


def test_the_capture_condition_alike():
    cfg = HuntingConfig(capture_tol_r=0.5, capture_tol_beta=0.05)
    _, meas = _measurement(cfg, 400)
    batch = sim.capture_condition(meas, cfg)
    one = [
        all(
            sim.in_tolerance_one(meas.err_r[b, i], meas.err_beta[b, i], 0.5, 0.05)
            for i in range(cfg.n_pursuers)
        )
        for b in range(400)
    ]
    assert list(batch) == one and 0 < batch.sum() < 400


@pytest.mark.parametrize(
    "clip, graph", [(50.0, "all"), (2.5, "all"), (50.0, "ring"), (50.0, "disk")]
)
def test_observations_alike(clip, graph):
    cfg = HuntingConfig(
        n_pursuers=5, obs_distance_clip=clip, v_min=-5.0, comm_graph=graph, comm_radius=35.0
    )
    bodies, meas = _measurement(cfg)
    speeds = bodies[:, :5, 3]
    heard = None if graph == "all" else comm.adjacency(bodies[:, :5], cfg)
    assert heard is None or 0 < heard.mean() < 1
    batch = observation.observe(meas, speeds, cfg, heard=heard)
    low, high = (b[: observation.OBS_DIM] for b in observation.observation_bounds(cfg))
    scales = observation.observation_params(cfg)
    code = comm.graph_code(cfg)
    for b in range(len(bodies)):
        out = np.empty((5, observation.OBS_DIM), dtype=np.float32)
        rel = np.stack([getattr(meas.rel, f)[b] for f in meas.rel._fields])
        trig = np.stack([np.cos(rel[5]), np.sin(rel[5])])
        observation.observe_one(
            out, rel, trig, meas.err_beta[b], speeds[b], 5, scales, low, high,
            code, cfg.comm_radius, bodies[b],
        )  # fmt: skip
        assert np.allclose(out, batch[b], atol=1e-6)
        if heard is not None:
            one = [[comm.hears_one(i, j, 5, code, cfg.comm_radius, bodies[b]) for j in range(5)]
                   for i in range(5)]  # fmt: skip
            assert np.array_equal(one, heard[b])


REWARD_WEIGHTS = {
    1: {"reward_version": 1, "capture_bonus": 50.0, "reward_control_weight": 0.3},
    2: {"reward_version": 2, "capture_reward": 5.0, "slot_weight": 0.2, "shaping_weight": 3.0},
}


@pytest.mark.parametrize("version", [1, 2])
@pytest.mark.parametrize("completed", [False, True])
def test_rewards_alike(completed, version):
    cfg = HuntingConfig(**REWARD_WEIGHTS[version])
    _, meas = _measurement(cfg)
    actions = RNG.uniform(-1.5, 1.5, (64, 3, 2))
    flags = np.full(64, completed)
    previous = RNG.uniform(0.0, 3.0, (64, 3))  # the errors before the step (version 2)
    batch = reward.reward(meas, actions, flags, cfg, previous_error=previous)
    shaping = reward.formation_error(meas, cfg)
    weights = reward.reward_params(cfg)
    assert weights[reward.W.reward_version] == version and weights[reward.W.r0] == cfg.r0
    assert weights[reward.W.capture_bonus] == cfg.capture_bonus
    assert weights[reward.W.capture_reward] == cfg.capture_reward
    for b in range(64):
        for i in range(3):
            u0, u1 = np.clip(actions[b, i], -1.0, 1.0)
            value, error = reward.reward_one(
                meas.err_r[b, i], meas.err_beta[b, i], u0, u1, completed, False, weights,
                previous[b, i],
            )  # fmt: skip
            assert math.isclose(value, batch[b, i], abs_tol=1e-9)
            assert math.isclose(error, shaping[b, i], abs_tol=1e-12)


@pytest.mark.parametrize(
    "weights",
    [
        {"reward_version": 1, "reward_collision_weight": 2.0},
        {"reward_version": 2, "contact_weight": 0.3},
    ],
)
def test_a_contacts_cost_alike(weights):
    cfg = HuntingConfig(**weights, robot_radius=0.5)
    _, meas = _measurement(cfg)
    actions = RNG.uniform(-1, 1, (64, 3, 2))
    contacts = RNG.random((64, 3)) < 0.5
    previous = reward.slot_distance(meas, cfg)
    flags = np.zeros(64, dtype=bool)
    batch = reward.reward(meas, actions, flags, cfg, contacts, previous)
    alone = reward.reward(meas, actions, flags, cfg, None, previous)
    paid = cfg.reward_collision_weight if cfg.reward_version == 1 else cfg.contact_weight
    assert np.allclose(alone - batch, paid * contacts)
    weights = reward.reward_params(cfg)
    for b in range(64):
        for i in range(3):
            value, _ = reward.reward_one(
                meas.err_r[b, i], meas.err_beta[b, i], *actions[b, i], False, contacts[b, i],
                weights, previous[b, i],
            )  # fmt: skip
            assert math.isclose(value, batch[b, i], abs_tol=1e-9)


def _world_bodies(cfg, count=64):
    """Bodies scattered among a batch's obstacles, many of them inside one."""
    sim = BatchedHunting(cfg, num_envs=count, seed=3)
    sim.reset()
    bodies = sim.state.bodies.copy()
    obstacles = sim.state.obstacles
    pick = RNG.integers(0, cfg.obstacle_count, bodies.shape[:2])
    centre = np.take_along_axis(obstacles[..., :2], pick[..., None], axis=1)
    near = RNG.random(bodies.shape[:2]) < 0.5
    offset = RNG.normal(0.0, 3.0, bodies.shape[:2] + (2,))
    bodies[..., :2] = np.where(near[..., None], centre + offset, bodies[..., :2])
    bodies[:, 1, :2] = bodies[:, 0, :2] + RNG.normal(0.0, 0.4, (count, 2))  # pursuers touching
    return bodies, obstacles


@pytest.mark.parametrize("arena", [0.0, 40.0])
def test_contacts_and_threats_alike(arena):
    cfg = HuntingConfig(
        n_pursuers=4, obstacle_count=6, robot_radius=0.5, arena_half_width=arena,
        obstacle_spread=30.0, start_distance_max=30.0, start_distance_min=12.0,
    )  # fmt: skip
    bodies, obstacles = _world_bodies(cfg)
    moved, touched = world.resolve_contacts(bodies, obstacles, cfg)
    threats = world.threat_points(bodies, obstacles, cfg)
    assert touched.any() and (threats[..., :2] != bodies[:, -1:, :2]).any()
    for b in range(len(bodies)):
        one = bodies[b].copy()
        flags = np.zeros(4, dtype=bool)
        world.resolve_contacts_one(one, 4, obstacles[b], arena, 0.5, flags, np.empty((4, 2)))
        assert np.allclose(one, moved[b], atol=1e-9) and np.array_equal(flags, touched[b])
        view = np.empty((4 + threats.shape[1] + 1, 4))
        world.threat_points_one(view, bodies[b], 4, obstacles[b], arena, cfg.prey_avoid_range)
        assert np.allclose(view[4:-1, :2], threats[b, :, :2], atol=1e-9)
        assert np.array_equal(view[:4], bodies[b, :4]) and np.array_equal(view[-1], bodies[b, -1])


@pytest.mark.parametrize("arena", [0.0, 40.0])
def test_world_fields_alike(arena):
    cfg = HuntingConfig(
        n_pursuers=4, obstacle_count=6, robot_radius=0.5, arena_half_width=arena, obs_obstacles=4,
        obstacle_spread=30.0, start_distance_max=30.0, start_distance_min=12.0,
    )  # fmt: skip
    bodies, obstacles = _world_bodies(cfg)
    batch = world_observation.observe_world(bodies[:, :4], obstacles, cfg)
    for b in range(len(bodies)):
        out = np.empty((4, world_observation.sensed_fields(cfg)), dtype=np.float32)
        theta = bodies[b, :4, 2]
        world_observation.observe_world_one(
            out, bodies[b], 4, obstacles[b], 4, arena, cfg.obstacle_sensing_range,
            np.empty((2, 4)), np.cos(theta), np.sin(theta),
        )  # fmt: skip
        assert np.allclose(out, batch[b], atol=1e-6)


def test_start_uniforms_are_the_keys_and_the_names_own():
    keys = RNG.integers(0, 2**63, 20_000, dtype=np.uint64)
    jitter = noise.start_uniforms(keys, "prey_speed_jitter", 3)
    assert jitter.shape == (20_000, 3) and (jitter >= 0).all() and (jitter < 1).all()
    # a function of the key alone: the same episode in another batch gets the same values
    assert np.array_equal(noise.start_uniforms(keys[[7]], "prey_speed_jitter", 3), jitter[[7]])
    # other names, other counters and the in-episode streams 0 and 1 are uncorrelated with it
    others = [
        noise.start_uniforms(keys, "obstacle_x", 1)[:, 0],
        jitter[:, 1],
        noise.counter_uniform(keys, np.zeros(len(keys), dtype=np.int64), 0),
        noise.counter_uniform(keys, np.zeros(len(keys), dtype=np.int64), 1),
    ]
    for other in others:
        assert abs(np.corrcoef(jitter[:, 0], other)[0, 1]) < 0.03
    assert abs(jitter.mean() - 0.5) < 0.01


@pytest.mark.parametrize("dt", [0.1, 0.01, 0.05, 1 / 3, 0.2])
def test_episode_time_is_rounded_as_np_round_and_alike(dt):
    steps = np.arange(0, 20_000)
    time = sim.episode_time(steps, dt)
    assert np.array_equal(time, np.round(steps * dt, 9))
    assert np.array_equal(time[::97], [sim.episode_time_one(int(k), dt) for k in steps[::97]])


@pytest.mark.parametrize("terminate_on_capture", [True, False])
def test_episode_end_alike(terminate_on_capture):
    cfg = HuntingConfig(max_cycles=50, terminate_on_capture=terminate_on_capture)
    captured = RNG.uniform(size=400) < 0.3
    step = RNG.integers(0, 100, 400)
    terminated, truncated = sim.episode_end(captured, step, cfg)
    one = [
        sim.episode_end_one(c, s, float(cfg.max_cycles), terminate_on_capture)
        for c, s in zip(captured, step)
    ]
    assert np.array_equal(terminated, [t for t, _ in one])
    assert np.array_equal(truncated, [t for _, t in one])
    assert not (terminated & truncated).any() and (truncated == ((step >= 50) & ~terminated)).all()
