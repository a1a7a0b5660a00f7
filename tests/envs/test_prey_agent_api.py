"""The prey agent at every entry point: bad input refused by name, auto-reset, TorchRL's two
groups, and the entry points that cannot drive an agent prey saying so."""

import numpy as np
import pytest
import torch
from torchrl.envs.libs.pettingzoo import PettingZooWrapper
from torchrl.envs.utils import check_env_specs

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.envs.vec_env import HuntingVecEnv
from hunting_env.observe.prey_observation import TURN_RATE

AGENT = HuntingConfig(prey_mode="agent")


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_batched_core_refuses_bad_prey_actions(backend):
    sim = BatchedHunting(AGENT, num_envs=2, seed=0, backend=backend)
    sim.reset()
    actions = np.zeros((2, 3, 2))
    with pytest.raises(ValueError, match=r"prey_actions are needed, \(2,\) or \(2, 1\)"):
        sim.step(actions)
    with pytest.raises(ValueError, match=r"prey_actions have shape \(2, 2\); allowed: \(2,\)"):
        sim.step(actions, prey_actions=np.zeros((2, 2)))
    with pytest.raises(ValueError, match="non-finite value at index"):
        sim.step(actions, prey_actions=[0.0, np.inf])
    with pytest.raises(ValueError, match="dtype"):
        sim.step(actions, prey_actions=np.array(["a", "b"]))
    assert sim.state.step.tolist() == [0, 0]  # nothing was stepped
    scripted = BatchedHunting(HuntingConfig(), num_envs=2, seed=0, backend=backend)
    scripted.reset()
    with pytest.raises(ValueError, match="the prey is scripted \\(prey_mode='reactive'\\)"):
        scripted.step(actions, prey_actions=np.zeros(2))
    with pytest.raises(RuntimeError, match="it observes only with prey_mode='agent'"):
        scripted.prey_observations()


def test_reconfigure_keeps_whether_the_prey_is_an_agent():
    sim = BatchedHunting(AGENT, num_envs=1)
    with pytest.raises(ValueError, match="whether the prey is an agent"):
        sim.reconfigure(AGENT.replace(prey_mode="straight"))
    sim.reconfigure(AGENT.replace(prey_speed=5.0))  # anything else may change


def test_parallel_env_refuses_bad_prey_actions_by_name():
    env = hunting_env.parallel_env(prey_mode="agent")
    env.reset(seed=0)
    pursuers = {a: np.zeros(2, dtype=np.float32) for a in env.pursuers}
    cases = {
        "no action for agent\\(s\\) \\['prey_0'\\]": pursuers,
        "action for 'prey_0' has shape \\(2,\\); allowed: \\(1,\\) \\(normalised turn rate\\)": {
            **pursuers,
            "prey_0": np.zeros(2),
        },
        "action for 'prey_0' is \\[nan\\]; allowed: finite numbers": {
            **pursuers,
            "prey_0": [float("nan")],
        },
        "unknown agent 'prey_1'": {**pursuers, "prey_0": [0.0], "prey_1": [0.0]},
    }
    for message, actions in cases.items():
        with pytest.raises(ValueError, match=message):
            env.step(actions)
    obs, *_ = env.step({**pursuers, "prey_0": np.array([0.5], dtype=np.float32)})
    assert obs["prey_0"][TURN_RATE] == pytest.approx(0.5)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_auto_reset_returns_the_prey_last_and_first_observations(backend):
    cfg = AGENT.replace(max_cycles=5)
    sim = BatchedHunting(cfg, num_envs=3, seed=4, autoreset=True, backend=backend)
    sim.reset()
    for _ in range(5):
        out = sim.step(np.zeros((3, 3, 2)), prey_actions=np.full(3, 0.7))
    assert out.truncated.all() and out.final_prey_obs is not None
    assert np.allclose(out.final_prey_obs[:, TURN_RATE], 0.7)  # the ended episodes turned
    assert np.array_equal(out.prey_obs[:, TURN_RATE], np.zeros(3))  # the new ones have not
    assert np.array_equal(out.prey_obs, sim.prey_observations())


def test_torchrl_sees_a_pursuer_group_and_a_prey_group():
    env = hunting_env.parallel_env(prey_mode="agent", max_cycles=20)
    wrapped = PettingZooWrapper(
        env,
        return_state=True,
        group_map={"pursuer": env.pursuers, "prey": ["prey_0"]},
        use_mask=False,
    )
    check_env_specs(wrapped)
    wrapped.set_seed(0)
    rollout = wrapped.rollout(30, break_when_any_done=False)
    assert rollout["pursuer", "observation"].shape == (30, 3, 12)
    assert rollout["prey", "observation"].shape == (30, 1, 23)
    assert rollout["prey", "action"].shape == (30, 1, 1)
    team = rollout["next", "pursuer", "reward"].mean(dim=1)
    assert torch.allclose(rollout["next", "prey", "reward"][:, 0], -team, atol=1e-5)
    assert rollout["next", "prey", "truncated"][19].all()


@pytest.mark.parametrize(
    "make",
    [
        lambda: HuntingVecEnv(AGENT, num_episodes=2),
        lambda: hunting_env.CentralizedHuntingEnv(config=AGENT),
    ],
    ids=["sb3_vec_env", "centralized_view"],
)
def test_pursuer_only_entry_points_say_that_they_cannot_drive_an_agent_prey(make):
    with pytest.raises(ValueError, match="prey_mode='agent'.*parallel_env"):
        make()
