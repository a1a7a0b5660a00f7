"""RLlib on a local Ray instance: one training iteration, one evaluation, and the Lyapunov law
as a non-trainable RLlib module. Runs in the RLlib virtual environment (gymnasium 1.2.2)."""

import json
import subprocess
import sys

import gymnasium
import numpy as np
import pytest


def run(*args, timeout=600):
    return subprocess.run(
        [sys.executable, "-m", *args], capture_output=True, text=True, timeout=timeout
    )


def tiny(batch, cycles, episodes, out):
    """Options of one short RLlib iteration writing to ``out``."""
    return (
        "--iterations",
        "1",
        "--batch-size",
        str(batch),
        "--epochs",
        "1",
        "--max-cycles",
        str(cycles),
        "--eval-episodes",
        str(episodes),
        "--out",
        str(out),
    )


def test_gymnasium_is_the_version_rllib_pins():
    assert gymnasium.__version__ == "1.2.2"


def test_one_iteration_one_evaluation_and_the_scripted_module(tmp_path):
    result = run(
        "hunting_env.training.backends.rllib.train", *tiny(600, 60, 2, tmp_path), "--compare"
    )
    assert result.returncode == 0, result.stderr[-3000:]
    summary = json.loads((tmp_path / "rllib_summary.json").read_text())
    assert summary["history"][0]["env_steps"] >= 600
    assert summary["history"][0]["modules_trained"] == ["shared"]
    learned, scripted = summary["learned_eval_return"], summary["lyapunov_eval_return"]
    assert np.isfinite(learned) and np.isfinite(scripted)
    # an untrained policy barely moves; the Lyapunov law closes in on its slot
    assert scripted > learned


def test_one_iteration_trains_the_pursuers_and_the_prey_module(tmp_path):
    result = run(
        "hunting_env.training.backends.rllib.train", *tiny(600, 60, 1, tmp_path), "--prey-agent"
    )
    assert result.returncode == 0, result.stderr[-3000:]
    summary = json.loads((tmp_path / "rllib_summary.json").read_text())
    assert summary["history"][0]["modules_trained"] == ["prey", "shared"]
    assert np.isfinite(summary["learned_eval_return"])


def test_user_mistake_is_one_line():
    result = run("hunting_env.training.backends.rllib.train", "--scenario", "nowhere")
    assert result.returncode == 2 and "unknown scenario" in result.stderr
    assert "Traceback" not in result.stderr
    for mistake, says in (
        (["--set", "no_such_field=1"], "no_such_field"),
        (["--tolerance-curriculum", "0.5", "1000"], "tolerance_curriculum"),
        (["--envs-per-runner", "0"], "--envs-per-runner"),
    ):
        result = run("hunting_env.training.backends.rllib.train", *mistake)
        assert result.returncode == 2 and says in result.stderr, result.stderr
        assert "Traceback" not in result.stderr


def test_cli_routes_train_to_rllib(tmp_path):
    result = run("hunting_env.cli", "train", "--backend", "rllib", *tiny(300, 30, 1, tmp_path))
    assert result.returncode == 0, result.stderr[-3000:]
    summary = json.loads((tmp_path / "rllib_summary.json").read_text())
    assert summary["history"][0]["env_steps"] >= 300


def test_older_pettingzoo_without_a_registry_still_imports():
    import pettingzoo

    import hunting_env

    assert pettingzoo.__version__ == "1.24.3"
    assert not hasattr(pettingzoo, "register")
    assert hunting_env.register_pettingzoo() is False
    env = hunting_env.parallel_env()
    env.reset(seed=0)
    assert len(env.agents) == 3


def test_rewards_are_scaled_and_the_task_is_changed_by_set():
    from hunting_env.training.backends.rllib.env import make_env

    plain = make_env({"scenario": "reactive", "overrides": {"obs_version": 1}})
    scaled = make_env(
        {"scenario": "reactive", "overrides": {"obs_version": 1}, "reward_scale": 0.01}
    )
    obs, _ = plain.reset(seed=3)
    scaled.reset(seed=3)
    assert obs["pursuer_0"].shape == (19,)  # observation version 1
    actions = {agent: np.array([0.5, -0.2], dtype=np.float32) for agent in obs}
    rewards, small = plain.step(actions)[1], scaled.step(actions)[1]
    assert set(rewards) == set(small) and any(r != 0 for r in rewards.values())
    for agent, reward in rewards.items():
        assert small[agent] == pytest.approx(0.01 * reward)


def test_the_exported_actor_plays_the_modules_clipped_mean(tmp_path):
    import torch
    from ray.rllib.algorithms.ppo.torch.default_ppo_torch_rl_module import (
        DefaultPPOTorchRLModule,
    )
    from ray.rllib.core.rl_module.rl_module import RLModuleSpec

    from hunting_env.training.backends.benchmarl.policy import BenchMARLPolicy
    from hunting_env.training.backends.rllib.actor import export_actor

    box = gymnasium.spaces.Box(-1.0, 1.0, (19,))
    model = {"fcnet_hiddens": [16, 16], "fcnet_activation": "tanh", "vf_share_layers": False}
    module = RLModuleSpec(
        module_class=DefaultPPOTorchRLModule,
        observation_space=box,
        action_space=gymnasium.spaces.Box(-1.0, 1.0, (2,)),
        model_config=model,
    ).build()
    with torch.no_grad():
        for parameter in module.pi.parameters():
            parameter.mul_(8.0)  # means beyond the action bounds too
    network = export_actor(module, [16, 16], 19, tmp_path / "model.pt")
    assert network["squash"] == "clip"
    record = {"args": {"algo": "ppo", "scenario": "mixed", "backend": "rllib"}, "network": network}
    record |= {"config": {"obs_version": 1}, "obs_size": 19}
    (tmp_path / "run.json").write_text(json.dumps(record))
    obs = np.random.default_rng(0).normal(size=(64, 19)).astype(np.float32)
    with torch.no_grad():
        mean = module.forward_inference({"obs": torch.from_numpy(obs)})["action_dist_inputs"]
    mean = mean[:, :2].numpy()
    assert (np.abs(mean) > 1).any() and (np.abs(mean) < 1).any()
    np.testing.assert_allclose(BenchMARLPolicy(tmp_path)(obs), np.clip(mean, -1, 1), atol=1e-5)


def test_a_trained_run_plays_in_the_package_and_its_curriculum_reaches_the_samplers(tmp_path):
    import ray
    from ray.tune.registry import register_env

    from hunting_env import HuntingConfig
    from hunting_env.paper.episodes import play
    from hunting_env.training.backends.rllib import env as rllib_env
    from hunting_env.training.backends.rllib import train as rllib_train
    from hunting_env.training.recipes.curriculum import ToleranceCurriculum
    from hunting_env.training.runs.policy import load_run

    argv = [*tiny(400, 40, 1, tmp_path), "--set", "obs_version=1", "--envs-per-runner", "2"]
    result = run(
        "hunting_env.training.backends.rllib.train", *argv, "--tolerance-curriculum", "3", "1e6"
    )
    assert result.returncode == 0, result.stderr[-3000:]
    record = json.loads((tmp_path / "run.json").read_text())
    assert record["args"]["backend"] == "rllib" and record["obs_size"] == 19
    assert record["agent_steps"] == 3 * record["env_steps"] >= 1200
    policy = load_run(tmp_path)
    scores = play(HuntingConfig.from_scenario("reactive", obs_version=1, max_cycles=30), policy, 2)
    assert len(scores.success) == 2

    args = rllib_train.build_parser().parse_args(["--envs-per-runner", "2", "--out", str(tmp_path)])
    args.changes = {}
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
    try:
        register_env(rllib_train.ENV_NAME, rllib_env.make_env)
        algo = rllib_train.build_config(args).build_algo()
        curriculum = ToleranceCurriculum(start_factor=3.0, until=1000)
        task = HuntingConfig.from_scenario("reactive")
        for steps, factor in ((0, 3.0), (500, 2.0), (1000, 1.0)):
            rllib_env.set_tolerances(algo, curriculum, steps)
            envs = rllib_env.hunting_envs(algo.env_runner)
            assert len(envs) == 2
            for env in envs:
                assert env.config.capture_tol_r == task.capture_tol_r  # the task's own
                assert env.sim.cfg.capture_tol_r == pytest.approx(factor * task.capture_tol_r)
        algo.stop()
    finally:
        ray.shutdown()
