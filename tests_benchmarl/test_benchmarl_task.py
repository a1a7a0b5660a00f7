"""The BenchMARL task (hunting_env/training/benchmarl_task.py), in BenchMARL's own virtual
environment: each of its algorithms runs a short experiment on hunting-env unchanged."""

import json

import numpy as np
import pytest
import torch
from torchrl.envs.utils import check_env_specs

from hunting_env.training.benchmarl_task import (
    ALGORITHMS,
    SUITE_SCENARIOS,
    HuntingClass,
    HuntingTask,
    main,
)


def test_the_task_builds_the_native_env_with_its_specs():
    task = HuntingTask.REACTIVE.get_task(config={"n_pursuers": 3, "max_cycles": 50})
    env = task.get_env_fun(num_envs=4, continuous_actions=True, seed=0, device="cpu")()
    check_env_specs(env)
    assert env.batch_size == (4,) and task.max_steps(env) == 50
    assert task.group_map(env) == {"pursuer": ["pursuer_0", "pursuer_1", "pursuer_2"]}
    assert set(task.observation_spec(env).keys()) == {"pursuer"}
    assert task.state_spec(env)["state"].shape == (3 * 19 + 1,)
    assert task.action_spec(env)["pursuer", "action"].shape == (3, 2)
    assert env.configs[0].prey_mode == "reactive"


def test_the_reward_scale_of_the_task_scales_the_pursuers_rewards_only():
    from torchrl.envs import TransformedEnv

    rewards = []
    for config in ({}, {"reward_scale": 0.01}):
        task = HuntingTask.STRAIGHT.get_task(config=config)
        env = TransformedEnv(task.get_env_fun(3, True, 0, "cpu")())
        for transform in task.get_env_transforms(env):
            env.append_transform(transform)
        torch.manual_seed(0)
        rewards.append(env.rollout(5)["next", "pursuer", "reward"])
        assert (
            env.base_env.configs[0]
            == HuntingTask.STRAIGHT.get_task(config={}).get_env_fun(3, True, 0, "cpu")().configs[0]
        )  # reward_scale is the task's, not a config field
    torch.testing.assert_close(rewards[1], rewards[0] * 0.01)
    assert not torch.equal(rewards[0], rewards[1])


def test_log_info_reports_the_capture_rate_of_ended_episodes():
    done = torch.tensor([[True], [True], [False], [True]])
    terminated = torch.tensor([[True], [False], [False], [False]])
    from tensordict import TensorDict

    batch = TensorDict({"next": {"done": done, "terminated": terminated}}, batch_size=[4])
    assert HuntingClass.log_info(batch) == {"collection/capture_rate": pytest.approx(1 / 3)}


@pytest.mark.parametrize("algo", ALGORITHMS)
def test_each_algorithm_runs_an_experiment_of_a_few_hundred_frames(tmp_path, algo):
    argv = ["--algo", algo, "--frames", "400", "--quick", "--episodes", "3"]
    assert main([*argv, "--out", str(tmp_path)]) == 0
    record = json.loads((tmp_path / f"{algo}_s0" / "run.json").read_text())
    assert record["frames"] >= 400 and record["agent_steps"] == 3 * record["frames"]
    suite = np.load(tmp_path / f"{algo}_s0" / "suite.npz")
    for name in SUITE_SCENARIOS:
        success = suite[f"{name}/success"]
        assert success.shape == (3,) and set(np.unique(success)) <= {0.0, 1.0}
    assert list((tmp_path / f"{algo}_s0").glob("*/checkpoints/*.pt"))  # BenchMARL's own
