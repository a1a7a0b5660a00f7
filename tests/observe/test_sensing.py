"""Imperfect sensing (``hunting_env.observe.sensing``): noise of the stated size, delay, dropout,
all deterministic per seed and independent of the batch, and none of it touching the true state."""

import numpy as np
import pytest

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.observe.observation import ERR_R, SPEED, obs_fields

BACKENDS = ["numpy", "numba"]


def rollout(cfg, backend, envs=16, steps=50, seed=3):
    """Observations ``(T + 1, B, n, d)``, rewards and bodies along episodes of actions that do
    not depend on the observations (so that sensing cannot change the trajectory)."""
    sim = BatchedHunting(cfg, num_envs=envs, seed=seed, backend=backend)
    obs, rewards, bodies, infos = [sim.reset().copy()], [], [], []
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        out = sim.step(rng.uniform(-1, 1, (envs, cfg.n_pursuers, 2)))
        obs.append(out.obs.copy())
        rewards.append(out.rewards.copy())
        bodies.append(sim.state.bodies.copy())
        infos.append(out.infos["distance_error"].copy())
    return np.stack(obs), np.stack(rewards), np.stack(bodies), np.stack(infos)


@pytest.mark.parametrize("backend", BACKENDS)
def test_noise_has_the_stated_size_and_leaves_the_true_state_alone(backend):
    base = HuntingConfig(prey_mode="random")
    noisy = base.replace(sensing_noise={"ERR_R": 0.05, "SPEED": 0.02})
    exact_obs, exact_rewards, exact_bodies, exact_infos = rollout(base, backend)
    obs, rewards, bodies, infos = rollout(noisy, backend)
    assert np.array_equal(bodies, exact_bodies) and np.array_equal(rewards, exact_rewards)
    assert np.array_equal(infos, exact_infos)
    error = (obs - exact_obs).astype(np.float64)
    inside = exact_obs[..., SPEED] > 0.05  # away from the bound at 0, where noise is clipped
    assert abs(error[..., ERR_R].std() - 0.05) < 0.003 and abs(error[..., ERR_R].mean()) < 0.003
    assert abs(error[..., SPEED][inside].std() - 0.02) < 0.002
    others = [k for k in range(obs.shape[-1]) if k not in (ERR_R, SPEED)]
    assert np.array_equal(obs[..., others], exact_obs[..., others])
    sim = BatchedHunting(noisy, num_envs=1, backend=backend)
    assert (obs >= sim.obs_low).all() and (obs <= sim.obs_high).all()


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_delay_of_k_periods_shows_the_measurement_of_k_steps_ago(backend):
    base = HuntingConfig(prey_mode="reactive")
    exact, *_ = rollout(base, backend)
    delayed, *_ = rollout(base.replace(sensing_delay=3), backend)
    assert np.array_equal(delayed[3:], exact[:-3])
    assert all(np.array_equal(delayed[t], exact[0]) for t in range(3))


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_dropped_measurement_keeps_the_last_one(backend):
    base = HuntingConfig(prey_mode="reactive")
    exact, *_ = rollout(base, backend, envs=32)
    dropped, *_ = rollout(base.replace(sensing_dropout=0.3), backend, envs=32)
    assert np.array_equal(dropped[0], exact[0])  # a reset's observation always arrives
    fresh = (dropped[1:] == exact[1:]).all(-1)
    held = (dropped[1:] == dropped[:-1]).all(-1)
    assert (fresh | held).all()
    assert 0.25 < 1.0 - fresh.mean() < 0.35


@pytest.mark.parametrize("backend", BACKENDS)
def test_sensing_is_the_episodes_own_whatever_the_batch(backend):
    cfg = HuntingConfig.from_scenario(
        "noisy_sensing", sensing_delay=2, sensing_dropout=0.2, max_cycles=30
    )
    alone = BatchedHunting(cfg, num_envs=1, seed=21, backend=backend, autoreset=True)
    batch = BatchedHunting(cfg, num_envs=6, seed=17, backend=backend, autoreset=True)
    first_alone, first_batch = alone.reset(), batch.reset()
    assert np.array_equal(first_alone[0], first_batch[4])
    rng = np.random.default_rng(0)
    for _ in range(70):  # through an auto-reset
        actions = rng.uniform(-1, 1, (6, 3, 2))
        out_batch = batch.step(actions)
        out_alone = alone.step(actions[4:5])
        assert np.array_equal(out_alone.obs[0], out_batch.obs[4])
    again = BatchedHunting(cfg, num_envs=6, seed=17, backend=backend)
    assert np.array_equal(again.reset(), first_batch)


def test_bad_sensing_configs_name_the_field():
    with pytest.raises(ValueError, match="sensing_noise names the field 'RANGE'"):
        HuntingConfig(sensing_noise={"RANGE": 0.1})
    with pytest.raises(ValueError, match="sensing_noise\\['ERR_R'\\]"):
        HuntingConfig(sensing_noise={"ERR_R": -0.1})
    with pytest.raises(ValueError, match="sensing_dropout"):
        HuntingConfig(sensing_dropout=1.0)
    with pytest.raises(ValueError, match="sensing_delay"):
        HuntingConfig(sensing_delay=1.5)
    # the world's fields can be noisy too, once they are observed
    cfg = HuntingConfig(obs_obstacles=2, obstacle_count=2, sensing_noise={"OBSTACLE_1_SIN": 0.1})
    assert cfg.sensing_noise == (("OBSTACLE_1_SIN", 0.1),)
    assert "OBSTACLE_1_SIN" in obs_fields(cfg)


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_remembered_actions_are_the_pursuers_own_latest_first(backend):
    cfg = HuntingConfig.from_scenario("delayed", obs_last_actions=3, max_cycles=20)
    names = obs_fields(cfg)
    assert names[-6:] == tuple(
        f"LAST_ACTION_{j}_{part}" for j in range(3) for part in ("ACCEL", "TURN")
    )
    sim = BatchedHunting(cfg, num_envs=4, seed=0, backend=backend, autoreset=True)
    obs = sim.reset()
    assert (obs[..., -6:] == 0).all()
    rng = np.random.default_rng(0)
    given = []
    for t in range(30):  # through an auto-reset at step 20
        actions = rng.uniform(-1.5, 1.5, (4, 3, 2))
        out = sim.step(actions)
        given.append(np.clip(actions, -1, 1))
        since = t % 20 + 1 if t < 19 else None
        if t == 19:  # the new episode's first observation remembers nothing
            assert (out.obs[..., -6:] == 0).all()
            assert np.allclose(out.final_obs[..., -6:-4], given[-1])
        elif since is not None:
            base = len(names) - 6
            for j in range(min(3, since)):
                got = out.obs[..., base + 2 * j : base + 2 * j + 2]
                assert np.allclose(got, given[-1 - j])
    # the measured part is what it is without them
    plain = BatchedHunting(cfg.replace(obs_last_actions=0), num_envs=4, seed=0, backend=backend)
    assert np.array_equal(plain.reset(), BatchedHunting(cfg, num_envs=4, seed=0).reset()[..., :-6])
    with pytest.raises(ValueError, match="sensing_noise names the field 'LAST_ACTION_0_TURN'"):
        cfg.replace(sensing_noise={"LAST_ACTION_0_TURN": 0.1})


@pytest.mark.parametrize(
    "changes",
    [
        {"obs_version": 1, "obs_history": 4, "sensing_delay_max": 3, "sensing_dropout_max": 0.5},
        {"obs_history": 2, "obs_last_actions": 3, "sensing_delay": 2, "sensing_dropout": 0.3},
        {"obs_version": 1, "obs_last_actions": 1, "sensing_dropout": 0.8},
        {"obs_version": 1, "obs_history": 2, "sensing_delay_max": 3, "obstacle_count": 4,
         "obs_obstacles": 2, "robot_radius": 0.5},
    ],
    ids=["memory_recipe", "history_and_actions", "dropout", "world"],
)  # fmt: skip
def test_the_compiled_sensing_and_version_1_fields_are_the_numpy_ones_bit_for_bit(changes):
    """The numba backend senses, and makes version 1's fields, in compiled loops
    (``sensing.sense_one``, ``extension.version_1_fields_one``); the numpy backend in numpy:
    the observations are the same bits, through auto-resets."""
    cfg = HuntingConfig(n_pursuers=4, max_cycles=60, **changes)
    runs = {}
    for backend in ("numpy", "numba"):
        sim = BatchedHunting(cfg, num_envs=5, seed=3, backend=backend, autoreset=True)
        observed = [sim.reset().copy()]
        rng = np.random.default_rng(0)
        for _ in range(150):
            observed.append(sim.step(rng.uniform(-1.2, 1.2, (5, 4, 2))).obs.copy())
        runs[backend] = np.array(observed)
        if backend == "numba":
            assert sim._sensing.compiled  # the compiled loop did run
    assert np.array_equal(runs["numpy"], runs["numba"])
    assert runs["numpy"].std(axis=0).max() > 0.1  # the episodes moved and ended
