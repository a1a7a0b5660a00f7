"""Obstacles, walls and contacts (``hunting_env.model.world``): placement, the collision invariants
on both backends, collisions in infos and the reward, the prey's avoidance, the observed fields."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.model.world import CLEARANCE
from hunting_env.observe.observation import obs_fields

BACKENDS = ["numpy", "numba"]


def surface_gaps(state, rr):
    """``(B, n + 1, K)``: each body's distance from each obstacle's padded rim."""
    dx = state.bodies[:, :, None, 0] - state.obstacles[:, None, :, 0]
    dy = state.bodies[:, :, None, 1] - state.obstacles[:, None, :, 1]
    return np.hypot(dx, dy) - state.obstacles[:, None, :, 2] - rr


worlds = st.builds(
    dict,
    n_pursuers=st.integers(2, 6),
    obstacle_count=st.integers(1, 12),
    obstacle_radius_min=st.floats(0.5, 3.0),
    robot_radius=st.sampled_from([0.0, 0.3, 1.0]),
    arena_half_width=st.sampled_from([0.0, 70.0, 120.0]),
    obstacle_spread=st.floats(15.0, 60.0),
    substeps=st.integers(1, 3),
    prey_mode=st.sampled_from(["reactive", "straight", "random"]),
    v_min=st.sampled_from([0.0, -5.0]),
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(world=worlds, seed=st.integers(0, 2**31), style=st.sampled_from(["random", "ram", "bang"]))
@pytest.mark.parametrize("backend", BACKENDS)
def test_no_robot_is_ever_inside_an_obstacle_or_a_wall(backend, world, seed, style):
    cfg = HuntingConfig(**world, obstacle_radius_max=world["obstacle_radius_min"] + 3.0)
    sim = BatchedHunting(cfg, num_envs=8, seed=seed, backend=backend, autoreset=True)
    sim.reset()
    rng = np.random.default_rng(seed)
    rr, half = cfg.robot_radius, cfg.arena_half_width
    for _ in range(120):
        if style == "random":
            actions = rng.uniform(-1, 1, (8, cfg.n_pursuers, 2))
        elif style == "ram":  # full throttle, straight on: into whatever is ahead
            actions = np.tile([1.0, 0.0], (8, cfg.n_pursuers, 1))
        else:  # full throttle, turns at the bounds
            actions = rng.choice([-1.0, 1.0], (8, cfg.n_pursuers, 2)) * [1.0, 1.0]
            actions[..., 0] = 1.0
        out = sim.step(actions)
        state = sim.state
        assert surface_gaps(state, rr).min() >= -1e-9
        if half > 0.0:
            assert np.abs(state.bodies[..., :2]).max() <= half - rr + 1e-9
        assert np.isfinite(out.obs).all() and np.isfinite(out.rewards).all()
        assert set(np.unique(out.infos["collisions"])) <= {0, 1}


@pytest.mark.parametrize("arena", [0.0, 100.0])
def test_obstacles_start_clear_of_robots_walls_the_circle_and_each_other(arena):
    cfg = HuntingConfig(obstacle_count=10, robot_radius=0.5, arena_half_width=arena)
    sim = BatchedHunting(cfg, num_envs=300, seed=4)
    sim.reset()
    state = sim.state
    obstacles = state.obstacles
    placed = obstacles[..., 2] > 0
    assert placed.mean() > 0.95  # room for nearly all of them
    gaps = surface_gaps(state, cfg.robot_radius)  # (B, n + 1, K)
    assert (gaps[np.broadcast_to(placed[:, None], gaps.shape)] >= 0.5 + CLEARANCE - 1e-9).all()
    prey = state.bodies[:, -1, :2]
    to_prey = np.hypot(*(obstacles[..., :2] - prey[:, None]).transpose(2, 0, 1))
    assert (to_prey[placed] >= cfg.r0 + obstacles[..., 2][placed]).all()
    for b in range(len(obstacles)):
        disks = obstacles[b][placed[b]]
        gap = np.hypot(*(disks[:, None, :2] - disks[None, :, :2]).transpose(2, 0, 1))
        reach = disks[:, None, 2] + disks[None, :, 2] + 2 * cfg.robot_radius + CLEARANCE
        assert (gap + np.eye(len(disks)) * 1e9 >= reach - 1e-9).all()
        if arena:
            assert (np.abs(disks[:, :2]) + disks[:, 2:] + 2 * 0.5 <= arena).all()


def test_placement_is_the_episodes_own_whatever_the_batch():
    cfg = HuntingConfig(obstacle_count=8, robot_radius=0.5)
    alone = BatchedHunting(cfg, num_envs=1, seed=17)
    alone.reset()
    batch = BatchedHunting(cfg, num_envs=5, seed=14)  # slot 3 has seed 17
    batch.reset()
    assert np.array_equal(alone.state.obstacles[0], batch.state.obstacles[3])
    assert not np.array_equal(batch.state.obstacles[0], batch.state.obstacles[1])


CONTACT_WEIGHT = {1: "reward_collision_weight", 2: "contact_weight"}
"""The contact cost's weight in each reward version."""


def ram_into_an_obstacle(weight, backend, version=2):
    """Pursuer 0 at rest facing an obstacle 3 m ahead, driven at it at full throttle."""
    cfg = HuntingConfig(
        start="fixed",
        initial_pursuers=((-40.0, 0.0, 0.0, 0.0), (0.0, 40.0, 0.0, 0.0), (0.0, -40.0, 0.0, 0.0)),
        initial_prey=(0.0, 0.0, 0.0),
        prey_mode="straight",
        reward_version=version,
        **{CONTACT_WEIGHT[version]: weight},
        robot_radius=0.5,
    )
    sim = BatchedHunting(cfg, num_envs=1, seed=0, backend=backend)
    sim.reset()
    sim.state = sim.state._replace(obstacles=np.array([[[-33.5, 0.0, 3.0]]]))
    actions = np.zeros((1, 3, 2))
    actions[0, 0, 0] = 1.0
    return [sim.step(actions) for _ in range(20)], sim


@pytest.mark.parametrize("version", [1, 2])
@pytest.mark.parametrize("backend", BACKENDS)
def test_a_collision_is_counted_in_infos_and_costs_its_weight(backend, version):
    hit, sim = ram_into_an_obstacle(2.5, backend, version)
    free, _ = ram_into_an_obstacle(0.0, backend, version)
    counts = np.array([out.infos["collisions"][0] for out in hit])
    assert counts[:, 0].any() and not counts[:, 1:].any()
    assert sim.state.pursuers[0, 0, 0] <= -37.0 + 1e-9  # stopped at the rim, 3 + 0.5 m away
    for with_cost, without, count in zip(hit, free, counts):
        assert np.allclose(without.rewards - with_cost.rewards, 2.5 * count, atol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_reactive_prey_steers_clear_of_an_obstacle_ahead(backend):
    def run(avoid_range):
        cfg = HuntingConfig(
            start="fixed",
            initial_pursuers=((-60.0, 1.0, 0.0, 0.0), (-60.0, -1.0, 0.0, 0.0)),
            initial_prey=(0.0, 0.0, 0.0),
            n_pursuers=2,
            prey_mode="reactive",
            prey_avoid_range=avoid_range,
            robot_radius=0.5,
        )
        sim = BatchedHunting(cfg, num_envs=1, seed=0, backend=backend)
        sim.reset()
        sim.state = sim.state._replace(obstacles=np.array([[[30.0, 0.5, 4.0]]]))
        nearest = np.inf
        for _ in range(60):
            sim.step(np.zeros((1, 2, 2)))
            nearest = min(nearest, surface_gaps(sim.state, 0.5)[0, -1, 0])
        return nearest

    assert run(0.0) < 1e-6  # blind to it, the prey runs into it
    assert run(20.0) > 2.0


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_world_fields_are_what_the_state_says(backend):
    cfg = HuntingConfig(obstacle_count=6, robot_radius=0.5, obs_obstacles=3, arena_half_width=90)
    names = obs_fields(cfg)
    sim = BatchedHunting(cfg, num_envs=16, seed=2, backend=backend)
    sim.reset()
    rng = np.random.default_rng(0)
    for _ in range(40):
        obs = sim.step(rng.uniform(-1, 1, (16, 3, 2))).obs
        state, reach = sim.state, cfg.obstacle_sensing_range
        assert (obs >= sim.obs_low).all() and (obs <= sim.obs_high).all()
        pursuers = state.pursuers
        dx = state.obstacles[:, None, :, 0] - pursuers[..., 0, None]
        dy = state.obstacles[:, None, :, 1] - pursuers[..., 1, None]
        surface = np.sort(np.hypot(dx, dy) - state.obstacles[:, None, :, 2], axis=-1)
        for k in range(3):
            expected = np.where(surface[..., k] < reach, np.clip(surface[..., k], 0, reach), reach)
            got = obs[..., names.index(f"OBSTACLE_{k}_DISTANCE")]
            assert np.allclose(got, expected / reach, atol=1e-6)
            sin, cos = (obs[..., names.index(f"OBSTACLE_{k}_{p}")] for p in ("SIN", "COS"))
            assert np.allclose(sin**2 + cos**2, 1.0, atol=1e-5)
        walls = np.stack([90 - pursuers[..., 0], 90 + pursuers[..., 0],
                          90 - pursuers[..., 1], 90 + pursuers[..., 1]], -1).min(-1)  # fmt: skip
        expected = np.minimum(walls, reach) / reach
        assert np.allclose(obs[..., names.index("WALL_DISTANCE")], expected, atol=1e-6)


def test_both_backends_agree_with_the_world_on():
    cfg = HuntingConfig.from_scenario("obstacles", arena_half_width=120.0, substeps=2)
    runs = []
    for backend in BACKENDS:
        sim = BatchedHunting(cfg, num_envs=32, seed=9, backend=backend, autoreset=True)
        obs = [sim.reset().copy()]
        rng = np.random.default_rng(1)
        rows = []
        for _ in range(60):
            out = sim.step(rng.uniform(-1, 1, (32, 3, 2)))
            obs.append(out.obs.copy())
            rows.append((out.rewards.copy(), out.infos["collisions"].copy()))
        runs.append((np.stack(obs), rows))
    (obs_a, rows_a), (obs_b, rows_b) = runs
    assert np.allclose(obs_a, obs_b, atol=1e-5)
    for (rew_a, col_a), (rew_b, col_b) in zip(rows_a, rows_b):
        assert np.array_equal(col_a, col_b) and np.allclose(rew_a, rew_b, atol=1e-8)
    assert sum(col.sum() for _, col in rows_a) > 0  # contacts happened and were compared


def test_reconfigure_refuses_another_world():
    sim = BatchedHunting(HuntingConfig.from_scenario("obstacles"), num_envs=2)
    with pytest.raises(ValueError, match="obstacle_count"):
        sim.reconfigure(HuntingConfig.from_scenario("obstacles", obstacle_count=4))


@pytest.mark.parametrize(
    "changes, match",
    [
        ({"obstacle_count": 65}, "obstacle_count"),
        ({"obstacle_radius_max": 1.0}, "obstacle_radius_max"),
        ({"arena_half_width": 40.0}, "arena_half_width"),
        ({"obs_obstacles": -1}, "obs_obstacles"),
        ({"robot_radius": float("nan")}, "robot_radius"),
    ],
)
def test_bad_world_configs_name_the_field(changes, match):
    with pytest.raises(ValueError, match=match):
        HuntingConfig(**changes)
