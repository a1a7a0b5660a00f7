"""The native TorchRL environment over the batched core (hunting_env/envs/torchrl_env.py)."""

import numpy as np
import pytest
import torch
from torchrl.envs.utils import check_env_specs

import hunting_env
from hunting_env import HuntingConfig
from hunting_env.envs.torchrl_env import HuntingTorchRLEnv

SPEC_CONFIGS = [
    {"n_pursuers": 3},
    {"n_pursuers": 4, "prey_mode": "mixed", "obs_version": 1},
    {"n_pursuers": 6, "prey_mode": "reactive_noisy", "reward_sharing": "team"},
    {"n_pursuers": 3, "prey_mode": "agent", "obs_version": 1},
]


@pytest.mark.parametrize("overrides", SPEC_CONFIGS)
def test_specs_hold_on_several_configs(overrides):
    env = HuntingTorchRLEnv(num_envs=5, seed=0, max_cycles=40, **overrides)
    check_env_specs(env)
    n = overrides["n_pursuers"]
    rollout = env.rollout(60, break_when_any_done=False)
    assert rollout["pursuer", "observation"].shape[:3] == (5, 60, n)
    assert rollout["next", "pursuer", "reward"].shape == (5, 60, n, 1)
    assert rollout["next", "done"].any()  # max_cycles=40 ends every episode once
    assert torch.isfinite(rollout["next", "pursuer", "reward"]).all()
    assert ("prey" in env.group_map) == (overrides.get("prey_mode") == "agent")


def test_a_sequence_of_configs_is_one_batch_and_sizes_must_agree():
    configs = [HuntingConfig(prey_mode=m, n_pursuers=4) for m in ("straight", "reactive")]
    env = HuntingTorchRLEnv(configs, num_envs=3, seed=0)
    assert env.batch_size == (6,)
    check_env_specs(env)
    with pytest.raises(ValueError, match="same n_pursuers"):
        HuntingTorchRLEnv([HuntingConfig(n_pursuers=3), HuntingConfig(n_pursuers=4)])


def _parallel_episode(seed, actions, backend, **cfg):
    """Observations, rewards and ends of ParallelEnv episodes of one slot, with auto-reset as
    TorchRL does it: after an end, ``reset()`` (the slot's generator goes on)."""
    env = hunting_env.parallel_env(backend=backend, **cfg)
    observations, _ = env.reset(seed=seed)
    obs, rewards, dones, next_obs = [], [], [], []
    for step_actions in actions:
        obs.append(np.stack([observations[a] for a in env.pursuers]))
        act = {a: step_actions[i] for i, a in enumerate(env.pursuers)}
        observations, reward, terms, truncs, _ = env.step(act)
        next_obs.append(np.stack([observations[a] for a in env.pursuers]))
        rewards.append([reward[a] for a in env.pursuers])
        done = terms[env.pursuers[0]] or truncs[env.pursuers[0]]
        dones.append(done)
        if done:
            observations, _ = env.reset()
    return np.array(obs), np.array(next_obs), np.array(rewards), np.array(dones)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_a_seeded_batch_plays_the_parallel_envs_episodes_bit_for_bit(backend):
    cfg = {"n_pursuers": 3, "prey_mode": "reactive_noisy", "max_cycles": 7, "obs_version": 1}
    env = HuntingTorchRLEnv(num_envs=3, seed=40, backend=backend, **cfg)
    steps = 16  # two episodes and a part of a third in every slot
    actions = np.random.default_rng(1).uniform(-1.2, 1.2, (3, steps, 3, 2)).astype(np.float32)
    td = env.reset()
    rows = []
    for t in range(steps):
        td["pursuer", "action"] = torch.from_numpy(actions[:, t])
        step, td = env.step_and_maybe_reset(td)
        rows.append(step)
    rollout = torch.stack(rows, dim=1)
    for slot in range(3):
        obs, next_obs, rewards, dones = _parallel_episode(40 + slot, actions[slot], backend, **cfg)
        np.testing.assert_array_equal(rollout["pursuer", "observation"][slot].numpy(), obs)
        np.testing.assert_array_equal(rollout["next", "pursuer", "observation"][slot], next_obs)
        np.testing.assert_array_equal(
            rollout["next", "pursuer", "reward"][slot, ..., 0].numpy(), rewards.astype(np.float32)
        )
        np.testing.assert_array_equal(rollout["next", "done"][slot, :, 0].numpy(), dones)
        group_done = rollout["next", "pursuer", "done"][slot, :, :, 0].numpy()
        np.testing.assert_array_equal(group_done, np.repeat(dones[:, None], 3, axis=1))


def test_the_same_seed_gives_the_same_rollout_and_state_is_the_parallel_envs():
    def play():
        env = HuntingTorchRLEnv(num_envs=4, seed=7, prey_mode="random", max_cycles=30)
        torch.manual_seed(0)
        return env, env.rollout(50, break_when_any_done=False)

    (_, first), (_, second) = play(), play()
    assert (first == second).all()
    parallel = hunting_env.parallel_env(prey_mode="random", max_cycles=30)
    parallel.reset(seed=7 + 2)
    np.testing.assert_array_equal(first["state"][2, 0].numpy(), parallel.state())


def test_partial_reset_restarts_only_the_masked_episodes():
    env = HuntingTorchRLEnv(num_envs=3, seed=0)
    first = env.reset()
    _, current = env.step_and_maybe_reset(env.rand_action(first.clone()))
    current["_reset"] = torch.tensor([[True], [False], [False]])  # only slot 0
    moved = env.reset(current)
    observations = moved["pursuer", "observation"]
    # the others go on from where they were
    assert torch.equal(observations[1:], current["pursuer", "observation"][1:])
    assert not torch.equal(observations[1:], first["pursuer", "observation"][1:])
    fresh = HuntingTorchRLEnv(num_envs=1, seed=0)  # slot 0's next episode: its second draw
    fresh.reset()
    second = fresh.reset()["pursuer", "observation"][0]
    assert not torch.equal(second, first["pursuer", "observation"][0])
    assert torch.equal(observations[0], second)
    assert not moved["done"].any()


def test_the_prey_group_steers_the_prey():
    env = HuntingTorchRLEnv(num_envs=2, seed=3, prey_mode="agent")
    headings = []
    for turn in (-1.0, 1.0):
        env.set_seed(3)
        td = env.reset()
        td["pursuer", "action"] = torch.zeros(2, 3, 2)
        td["prey", "action"] = torch.full((2, 1, 1), turn)
        for _ in range(5):
            _, td = env.step_and_maybe_reset(td)
        headings.append(env.core.state.prey[:, 2].copy())
    assert (headings[1] > headings[0]).all()  # a left turn ends left of a right turn


@pytest.mark.parametrize(
    "bad, message",
    [
        (torch.full((2, 3, 2), float("nan")), "non-finite"),
        (torch.zeros(2, 3, 3), "shape"),
    ],
)
def test_bad_actions_are_refused_with_a_message(bad, message):
    env = HuntingTorchRLEnv(num_envs=2, seed=0)
    td = env.reset()
    td["pursuer", "action"] = bad
    with pytest.raises(ValueError, match=message) as info:
        env.step(td)
    assert "'pursuer', 'action'" in str(info.value)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"n_pursuers": 0}, "n_pursuers"),
        ({"num_envs": 0}, "num_envs"),
        ({"bogus_field": 1}, "unknown HuntingConfig field"),
    ],
)
def test_an_invalid_config_is_refused_with_its_name(kwargs, message):
    with pytest.raises(ValueError, match=message):
        HuntingTorchRLEnv(**kwargs)


def test_a_non_finite_prey_action_is_refused():
    env = HuntingTorchRLEnv(num_envs=2, seed=0, prey_mode="agent")
    td = env.rand_action(env.reset())
    td["prey", "action"] = torch.full((2, 1, 1), float("inf"))
    with pytest.raises(ValueError, match="'prey', 'action'.*non-finite"):
        env.step(td)
