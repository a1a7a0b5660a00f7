"""The BenchMARL task (hunting_env/training/backends/benchmarl/task.py), in BenchMARL's own virtual
environment: each of its algorithms runs a short experiment on hunting-env unchanged."""

import json

import numpy as np
import pytest
import torch
from torchrl.envs.utils import check_env_specs

from hunting_env.training.backends.benchmarl.task import (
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
    exported = (tmp_path / f"{algo}_s0" / "model.pt").is_file()
    assert exported == (algo != "maddpg")  # a Gaussian actor is exported, MADDPG's is not


def quick_experiment(tmp_path, algo="mappo", callbacks=(), **settings):
    """A BenchMARL experiment of the task with tiny batches and the ``settings``
    (``backends.benchmarl.experiment.Settings``' fields), built but not run."""
    from benchmarl.experiment import Experiment

    from hunting_env.training.backends.benchmarl.experiment import (
        Settings,
        algorithm_config,
        experiment_config,
        model_config,
    )

    return Experiment(
        task=HuntingTask.MIXED.get_task(config={}),
        algorithm_config=algorithm_config(algo, Settings(**settings)),
        model_config=model_config(True),
        critic_model_config=model_config(True),
        seed=0,
        config=experiment_config(200, tmp_path, True, True, True),
        callbacks=list(callbacks),
    )


@pytest.mark.parametrize("algo, squash", [("mappo", "tanh"), ("ippo", "tanh"), ("mappo", "clip")])
def test_the_exported_actor_acts_as_benchmarls_deterministic_policy(tmp_path, algo, squash):
    from hunting_env.training.backends.benchmarl.experiment import (
        batched_policy,
        export_actor,
        model_config,
    )
    from hunting_env.training.backends.benchmarl.policy import SQUASHES, actor_mlp

    experiment = quick_experiment(tmp_path, algo, tanh_normal=squash == "tanh")
    with torch.no_grad():  # away from the initial weights, so that actions saturate too
        for parameter in experiment.policy.parameters():
            parameter.add_(torch.randn_like(parameter) * 0.5)
    (tmp_path / "run").mkdir()
    path = tmp_path / "run" / "model.pt"
    network = export_actor(experiment.policy, model_config(True), 19, path, squash)
    assert network == {"num_cells": [64, 64], "activation": "tanh", "squash": squash}
    actor = actor_mlp(19, network)
    actor.load_state_dict(torch.load(path, weights_only=True)["actor"])
    obs = np.random.default_rng(0).normal(size=(6, 3, 19)) * 3
    expected = batched_policy(experiment.policy)(obs)
    with torch.no_grad():  # what BenchMARLPolicy plays
        location = actor(torch.tensor(obs, dtype=torch.float32))[..., :2]
        actions = SQUASHES[squash](location).numpy()
    np.testing.assert_allclose(actions, expected, atol=1e-5)
    assert np.abs(expected).max() > 0.99  # the comparison covers saturated actions


@pytest.mark.parametrize("algo", ["mappo", "ippo"])
def test_normalized_advantages_are_the_one_change_to_benchmarls_algorithm(tmp_path, algo):
    import dataclasses

    from benchmarl.algorithms import Ippo, Mappo

    from hunting_env.envs.torchrl_env import PURSUER_GROUP
    from hunting_env.training.backends.benchmarl.experiment import Settings, algorithm_config

    plain = quick_experiment(tmp_path, algo)
    normalized = quick_experiment(tmp_path, algo, normalize_advantage=True)
    assert not plain.losses[PURSUER_GROUP].normalize_advantage
    assert normalized.losses[PURSUER_GROUP].normalize_advantage
    assert normalized.losses[PURSUER_GROUP].normalize_advantage_exclude_dims == (-1,)
    assert isinstance(normalized.algorithm, {"mappo": Mappo, "ippo": Ippo}[algo])
    # every setting of BenchMARL's configuration is the same
    configs = [algorithm_config(algo, Settings(normalize_advantage=n)) for n in (False, True)]
    assert dataclasses.asdict(configs[0]) == dataclasses.asdict(configs[1])
    loss = normalized.losses[PURSUER_GROUP]
    assert loss.clip_epsilon == plain.losses[PURSUER_GROUP].clip_epsilon


def test_the_curriculum_widens_the_collectors_tolerances_and_narrows_them_by_agent_step(tmp_path):
    from hunting_env.training.backends.benchmarl.experiment import ToleranceCurriculumCallback
    from hunting_env.training.recipes.curriculum import ToleranceCurriculum

    callback = ToleranceCurriculumCallback(ToleranceCurriculum(3.0, until=3000), n_agents=3)
    experiment = quick_experiment(tmp_path, callbacks=[callback])
    configs = callback.env.configs
    assert callback.env is not experiment.test_env.base_env  # training only
    assert [c.capture_tol_r for c in configs] == [3.0] * len(configs)
    assert [c.capture_tol_beta for c in configs] == [pytest.approx(0.3)] * len(configs)
    experiment.total_frames = 500  # 1,500 agent-steps of 3,000: factor 2
    callback.on_batch_collected(None)
    assert callback.env.configs[0].capture_tol_r == pytest.approx(2.0)
    experiment.total_frames = 1000
    callback.on_batch_collected(None)
    assert callback.env.configs[0].capture_tol_r == 1.0
    assert experiment.test_env.base_env.configs[0].capture_tol_r == 1.0


def test_a_run_records_its_settings_and_plays_as_a_run_of_this_package(tmp_path):
    from hunting_env.training.runs.policy import load_run

    argv = ["--algo", "ippo", "--frames", "400", "--quick", "--episodes", "2", "--seed", "4"]
    tuned = ["--entropy-coef", "0.005", "--lmbda", "0.95", "--tolerance-curriculum", "3", "1e6"]
    tuned.append("--normalize-advantage")
    assert main([*argv, *tuned, "--out", str(tmp_path)]) == 0
    record = json.loads((tmp_path / "ippo_s4" / "run.json").read_text())
    assert record["entropy_coef"] == 0.005 and record["lmbda"] == 0.95
    assert record["normalize_advantage"] is True
    assert record["curriculum"] == {"start_factor": 3.0, "until": 1_000_000}
    policy = load_run(tmp_path / "ippo_s4")
    assert policy(np.zeros((2, 5, 19))).shape == (2, 5, 2)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--lmbda", "1.5"], "--lmbda 1.5: allowed a number in"),
        (["--entropy-coef", "-1"], "--entropy-coef -1.0: allowed a number >= 0"),
        (["--tolerance-curriculum", "30", "100"], "tolerance_curriculum="),
        (["--scale-mapping", "bogus"], "--scale-mapping 'bogus': allowed biased_softplus_<scale>"),
        (["--algo", "masac", "--normalize-advantage"], "--normalize-advantage: allowed with"),
    ],
)
def test_bad_settings_are_refused_with_what_is_allowed(argv, message, capsys):
    with pytest.raises(SystemExit):
        main(argv)
    assert message in capsys.readouterr().err
