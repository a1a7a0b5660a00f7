"""The batched core: B episodes together equal the same episodes one at a time."""

import numpy as np
import pytest

import hunting_env
from hunting_env import INFO_KEYS, BatchedHunting, HuntingConfig


@pytest.mark.parametrize("backend", ["numpy", "numba"])
@pytest.mark.parametrize("mode", ["straight", "reactive", "reactive_noisy", "random", "mixed"])
def test_batch_equals_episodes_one_at_a_time(mode, backend):
    cfg = HuntingConfig(n_pursuers=4, prey_mode=mode, max_cycles=80)
    batch = BatchedHunting(cfg, num_envs=6, seed=10, backend=backend)
    batch.reset()
    singles = [BatchedHunting(cfg, num_envs=1, seed=10 + k, backend=backend) for k in range(6)]
    for single in singles:
        single.reset()
    rng = np.random.default_rng(0)
    for _ in range(80):
        actions = rng.uniform(-1, 1, (6, 4, 2))
        together = batch.step(actions)
        for k, single in enumerate(singles):
            alone = single.step(actions[k : k + 1])
            assert np.array_equal(together.obs[k], alone.obs[0])
            assert np.array_equal(together.rewards[k], alone.rewards[0])
            assert np.array_equal(batch.state.bodies[k], single.state.bodies[0])
            assert together.terminated[k] == alone.terminated[0]


def test_parallel_env_is_the_batched_core_with_b_1():
    cfg = HuntingConfig(prey_mode="reactive_noisy")
    env = hunting_env.parallel_env(config=cfg)
    obs, _ = env.reset(seed=3)
    core = BatchedHunting(cfg, num_envs=1, seed=3)
    core_obs = core.reset()
    assert np.array_equal(np.stack([obs[a] for a in env.agents]), core_obs[0])
    actions = np.full((1, 3, 2), 0.5)
    out = env.step({a: actions[0, i] for i, a in enumerate(env.agents)})
    assert np.array_equal(
        np.stack([out[0][a] for a in env.possible_agents]), core.step(actions).obs[0]
    )


def test_autoreset_returns_final_observation_and_new_episode():
    cfg = HuntingConfig(max_cycles=5)
    batch = BatchedHunting(cfg, num_envs=3, autoreset=True, seed=0)
    batch.reset()
    reference = BatchedHunting(cfg, num_envs=3, seed=0)
    reference.reset()
    actions = np.zeros((3, 3, 2))
    for _ in range(4):
        out = batch.step(actions)
        assert out.final_obs is None
        reference.step(actions)
    out, ref = batch.step(actions), reference.step(actions)
    assert out.truncated.all() and not out.terminated.any()
    assert np.array_equal(out.final_obs, ref.obs)
    assert out.final_infos["time"] == pytest.approx([0.5] * 3)
    assert (batch.state.step == 0).all() and (out.infos["time"] == 0).all()
    # the new episode is the slot's generator's second episode
    reference.reset()
    assert np.array_equal(out.obs, reference.observations())


def test_seeds_per_slot_and_errors():
    with pytest.raises(ValueError, match="num_envs=0"):
        BatchedHunting(HuntingConfig(), num_envs=0)
    with pytest.raises(ValueError, match="2 seeds for 3"):
        BatchedHunting(HuntingConfig(), num_envs=3, seed=[1, 2])
    with pytest.raises(ValueError, match="seed=-1"):
        BatchedHunting(HuntingConfig(), num_envs=1, seed=-1)
    with pytest.raises(RuntimeError, match="before reset"):
        BatchedHunting(HuntingConfig()).step(np.zeros((1, 3, 2)))


def test_mixed_prey_draws_every_behaviour():
    batch = BatchedHunting(HuntingConfig(prey_mode="mixed"), num_envs=400, seed=0)
    batch.reset()
    assert set(np.unique(batch.state.prey_mode)) == {0, 1, 2, 3}


def test_capture_terminates_after_the_hold_time():
    """Pursuers placed in their slots, moving with the straight prey, are captured after
    exactly capture_hold_steps steps."""
    r0, heading = 10.0, 0.7
    slots = np.array([0.0, 2 * np.pi / 3, -2 * np.pi / 3])
    pursuers = tuple((-r0 * np.cos(p), -r0 * np.sin(p), heading, 10.0) for p in slots)
    cfg = HuntingConfig(
        start="fixed",
        initial_pursuers=pursuers,
        initial_prey=(0.0, 0.0, heading),
        prey_mode="straight",
        slot_assignment="fixed",
        v_min=0.0,
    )
    env = hunting_env.parallel_env(config=cfg)
    env.reset(seed=0)
    steps = 0
    while env.agents:
        _, rewards, terms, _, infos = env.step({a: np.zeros(2) for a in env.agents})
        steps += 1
    assert steps == cfg.capture_hold_steps
    assert all(terms.values()) and infos["pursuer_0"]["captured"] is True
    # on its slots from the start: the capture step pays the capture reward, less a trace of cost
    assert rewards["pursuer_0"] > 0.99 * cfg.capture_reward


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_parallel_env_infos_are_the_cores_infos_as_python_values(backend):
    env = hunting_env.parallel_env(
        n_pursuers=4, backend=backend, capture_tol_r=40.0, capture_hold_time=0.3, max_cycles=40
    )
    _, infos = env.reset(seed=1)
    rng = np.random.default_rng(0)
    taken = 0
    for _ in range(41):
        core = env.sim.infos()
        for i, agent in enumerate(env.possible_agents):
            expected = {
                key: (values[0, i] if values.ndim == 2 else values[0]).item()
                for key, values in core.items()
            }
            assert list(infos[agent]) == list(INFO_KEYS)
            assert infos[agent] == expected
            assert all(type(infos[agent][k]) is type(expected[k]) for k in INFO_KEYS)
        if not env.agents:
            break
        actions = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents}
        _, _, _, _, infos = env.step(actions)
        taken += 1
    # the episode ran and ended (by capture or at max_cycles), its last infos compared too
    assert taken > 0 and not env.agents and infos["pursuer_0"]["time"] > 0


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_reused_outputs_step_the_same_episodes(backend):
    # reuse_outputs writes each step into one of two sets of arrays in turn: the episodes are
    # the same bit for bit, through auto-resets, and a step's arrays come back two steps later
    cfg = HuntingConfig(n_pursuers=3, prey_mode="reactive_noisy", max_cycles=30)
    fresh = BatchedHunting(cfg, num_envs=3, seed=4, autoreset=True, backend=backend)
    reused = BatchedHunting(
        cfg, num_envs=3, seed=4, autoreset=True, backend=backend, reuse_outputs=True
    )
    fresh.reset(), reused.reset()
    rng = np.random.default_rng(0)
    seen = []
    for _ in range(70):
        actions = rng.uniform(-1, 1, (3, 3, 2))
        a, b = fresh.step(actions), reused.step(actions)
        for key in ("obs", "rewards", "terminated", "truncated"):
            assert np.array_equal(getattr(a, key), getattr(b, key)), key
        assert np.array_equal(fresh.state.bodies, reused.state.bodies)
    if backend == "numba":  # the compiled step writes into the sets it is given, in turn
        long = BatchedHunting(cfg.replace(max_cycles=10**6), num_envs=3, seed=4, reuse_outputs=True)
        long.reset()
        for _ in range(3):
            seen.append(long.step(rng.uniform(-1, 1, (3, 3, 2))).rewards)
        assert not np.shares_memory(seen[-1], seen[-2]) and np.shares_memory(seen[-1], seen[-3])


def _address(array: np.ndarray) -> int:
    return array.__array_interface__["data"][0]


def test_a_step_writes_into_arrays_nobody_holds_and_never_into_held_ones():
    # Without reuse_outputs, the compiled step takes the arrays of the step before last only
    # where no caller holds any of them: a kept observation, a view of one, a kept state or
    # a kept reward is never written again, and each episode is the one fresh arrays give.
    cfg = HuntingConfig(n_pursuers=3, prey_mode="reactive_noisy", max_cycles=25)
    sim = BatchedHunting(cfg, num_envs=4, seed=2, autoreset=True, backend="numba")
    reference = BatchedHunting(cfg, num_envs=4, seed=2, autoreset=True, backend="numba")
    sim.reset(), reference.reset()
    rng = np.random.default_rng(1)

    def step_both():
        actions = rng.uniform(-1, 1, (4, 3, 2))
        out, expected = sim.step(actions), reference.step(actions)
        assert np.array_equal(out.obs, expected.obs) and np.array_equal(
            out.rewards, expected.rewards
        )
        assert np.array_equal(sim.state.bodies, reference.state.bodies)
        reference._output_sets = [None, None]  # the reference always steps into fresh arrays
        return out

    address = _address(step_both().obs)  # nothing held: its arrays are free again
    step_both()
    assert _address(step_both().obs) == address
    kept = step_both()
    view, state = step_both().obs[1], sim.state
    copies = kept.obs.copy(), kept.rewards.copy(), view.copy(), state.bodies.copy()
    for _ in range(60):  # through auto-resets
        step_both()
    assert np.array_equal(kept.obs, copies[0]) and np.array_equal(kept.rewards, copies[1])
    assert np.array_equal(view, copies[2]) and np.array_equal(state.bodies, copies[3])
    assert not kept.obs.flags.writeable  # what a step returns stays read-only
