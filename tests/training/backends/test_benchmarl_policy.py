"""A BenchMARL run's exported actor (hunting_env/training/backends/benchmarl/policy.py) plays in
this environment, without BenchMARL: through ``load_run``, the evaluation and the benchmark."""

import dataclasses
import json
import re

import numpy as np
import pytest
import torch

from hunting_env import HuntingConfig
from hunting_env.observe.observation import obs_dim, obs_fields
from hunting_env.training.backends.benchmarl.policy import BenchMARLPolicy, actor_mlp
from hunting_env.training.runs.policy import load_run
from hunting_env.training.runs.record import CheckpointError

NETWORK = {"num_cells": [16, 16], "activation": "tanh", "squash": "tanh"}


def write_run(folder, seed=0, network=NETWORK, gain=1.0, backend="benchmarl"):
    """A run folder as ``benchmarl_task.run`` (or, ``backend="rllib"``, ``rllib_train.py``)
    writes it, with random weights (``gain`` times PyTorch's initial ones)."""
    cfg = HuntingConfig.from_scenario("mixed", n_pursuers=3, obs_version=1)
    torch.manual_seed(seed)
    actor = actor_mlp(obs_dim(cfg), network)
    with torch.no_grad():
        for parameter in actor.parameters():
            parameter.mul_(gain)
    folder.mkdir(parents=True)
    torch.save({"actor": actor.state_dict()}, folder / "model.pt")
    record = {
        "algo": "mappo",
        "args": {"algo": "mappo", "seed": seed, "scenario": "mixed", "backend": backend},
        "config": dataclasses.asdict(cfg),
        "observation_fields": list(obs_fields(cfg)),
        "obs_size": obs_dim(cfg),
        "network": network,
    }
    (folder / "run.json").write_text(json.dumps(record))
    return actor


def test_a_benchmarl_run_loads_and_acts_with_the_tanh_of_its_location(tmp_path):
    actor = write_run(tmp_path / "mappo_s0")
    policy = load_run(tmp_path / "mappo_s0")
    assert isinstance(policy, BenchMARLPolicy) and policy.obs_version == 1
    obs = np.random.default_rng(0).normal(size=(4, 5, 19)) * 3  # any team size
    with torch.no_grad():
        expected = torch.tanh(actor(torch.tensor(obs, dtype=torch.float32))[..., :2]).numpy()
    actions = policy(obs)
    assert actions.shape == (4, 5, 2) and np.abs(actions).max() <= 1.0
    np.testing.assert_allclose(actions, expected, atol=1e-6)


def test_an_unsquashed_benchmarl_run_clips_its_location(tmp_path):
    actor = write_run(tmp_path / "mappo_s0", network={**NETWORK, "squash": "clip"}, gain=4.0)
    obs = np.random.default_rng(1).normal(size=(8, 3, 19)) * 5
    with torch.no_grad():
        location = actor(torch.tensor(obs, dtype=torch.float32))[..., :2].numpy()
    actions = load_run(tmp_path / "mappo_s0")(obs)
    np.testing.assert_allclose(actions, np.clip(location, -1.0, 1.0), atol=1e-6)
    assert (np.abs(location) < 1).any() and (np.abs(location) > 1).any()  # both kinds of entry


def test_an_rllib_run_plays_through_the_same_exported_actor(tmp_path):
    network = {**NETWORK, "squash": "clip"}
    actor = write_run(tmp_path / "ppo_s0", network=network, gain=4.0, backend="rllib")
    policy = load_run(tmp_path / "ppo_s0")
    assert isinstance(policy, BenchMARLPolicy)
    obs = np.random.default_rng(2).normal(size=(8, 4, 19)) * 5
    with torch.no_grad():
        location = actor(torch.tensor(obs, dtype=torch.float32))[..., :2].numpy()
    np.testing.assert_allclose(policy(obs), np.clip(location, -1.0, 1.0), atol=1e-6)


def test_a_shared_multi_agent_mlp_is_copied_into_the_exported_layout(tmp_path):
    from torch import nn
    from torchrl.modules import MultiAgentMLP

    from hunting_env.training.runs.weights import shared_mlp_actor

    def mlp(share_params):
        torch.manual_seed(3)
        return MultiAgentMLP(
            n_agent_inputs=19, n_agent_outputs=4, n_agents=3, centralised=False,
            share_params=share_params, depth=2, num_cells=16, activation_class=nn.Tanh,
        )  # fmt: skip

    shared = mlp(share_params=True)
    actor = shared_mlp_actor(shared, 19, NETWORK)
    obs = torch.randn(5, 3, 19)
    with torch.no_grad():
        torch.testing.assert_close(actor(obs), shared(obs))
    with pytest.raises(ValueError, match="one MLP shared by the agents"):
        shared_mlp_actor(mlp(share_params=False), 19, NETWORK)
    # the TorchRL tutorial's runs (examples/torchrl_mappo.py) play through the same class
    write_run(tmp_path / "mappo_s0", backend="torchrl_tutorial")
    assert isinstance(load_run(tmp_path / "mappo_s0"), BenchMARLPolicy)


def test_a_benchmarl_run_refuses_observations_of_another_size(tmp_path):
    write_run(tmp_path / "mappo_s0")
    policy = load_run(tmp_path / "mappo_s0")
    with pytest.raises(ValueError, match="trained on observations of size 19"):
        policy(np.zeros((2, 3, 12)))  # observation version 0's size
    with pytest.raises(ValueError, match=r"allowed: \(\.\.\., 12\) or \(\.\.\., 19\)"):
        policy(np.zeros((2, 3, 13)))


def test_a_damaged_benchmarl_run_is_refused_by_name(tmp_path):
    write_run(tmp_path / "mappo_s0")
    (tmp_path / "mappo_s0" / "model.pt").write_bytes(b"not a model")
    with pytest.raises(CheckpointError, match="model.pt cannot be loaded"):
        load_run(tmp_path / "mappo_s0")
    write_run(tmp_path / "ippo_s0")
    record = json.loads((tmp_path / "ippo_s0" / "run.json").read_text())
    del record["network"]
    (tmp_path / "ippo_s0" / "run.json").write_text(json.dumps(record))
    with pytest.raises(CheckpointError, match="not a BenchMARL run record"):
        load_run(tmp_path / "ippo_s0")


def test_the_benchmark_plays_a_benchmarl_run(tmp_path, monkeypatch):
    from hunting_env.benchmark.command import main

    write_run(tmp_path / "runs" / "mappo_s3", seed=3)
    monkeypatch.chdir(tmp_path)
    argv = ["--tier", "easy", "--learned", "benchmarl_mappo=runs/mappo_s*", "--episodes", "2"]
    assert main([*argv, "--out", "out"]) == 0
    result = json.loads((tmp_path / "out" / "results" / "benchmarl_mappo_s3.json").read_text())
    assert result["instance"] == {"seed": 3, "run": "runs/mappo_s3"}
    assert result["method"] == "benchmarl_mappo" and not result["full_protocol"]
    assert {task["episodes"] for task in result["tasks"].values()} <= {1, 2}  # a paper case: 1


def test_a_benchmarl_run_without_an_exported_actor_says_which_runs_play(tmp_path):
    write_run(tmp_path / "maddpg_s0")
    record = json.loads((tmp_path / "maddpg_s0" / "run.json").read_text())
    record["network"] = None  # MADDPG's deterministic actor is not exported
    (tmp_path / "maddpg_s0" / "run.json").write_text(json.dumps(record))
    (tmp_path / "maddpg_s0" / "model.pt").unlink()
    with pytest.raises(CheckpointError, match="has no exported actor; MAPPO's, IPPO's"):
        load_run(tmp_path / "maddpg_s0")


@pytest.mark.parametrize(
    "damage, message",
    [
        ({"network": {**NETWORK, "num_cells": [-1]}}, "network.num_cells is [-1]"),
        ({"network": {**NETWORK, "num_cells": "wide"}}, "network.num_cells is 'wide'"),
        ({"network": {**NETWORK, "activation": "gelu"}}, "network.activation is 'gelu'"),
        ({"network": {**NETWORK, "squash": "sigmoid"}}, "network.squash is 'sigmoid'"),
        ({"obs_size": -1}, "obs_size is -1; allowed: an integer >= 1"),
        ({"network": "mlp"}, "'network' is 'mlp'; expected an object"),
    ],
)
def test_a_damaged_record_is_a_checkpoint_error_naming_the_field(tmp_path, damage, message):
    write_run(tmp_path / "mappo_s0")
    path = tmp_path / "mappo_s0" / "run.json"
    path.write_text(json.dumps({**json.loads(path.read_text()), **damage}))
    with pytest.raises(CheckpointError, match=re.escape(message)):
        load_run(tmp_path / "mappo_s0")


@pytest.mark.parametrize("seed", [None, "three"])
def test_a_record_without_its_seed_is_refused_by_the_benchmark_in_one_line(tmp_path, capsys, seed):
    from hunting_env.cli import main

    write_run(tmp_path / "mappo_s0")
    path = tmp_path / "mappo_s0" / "run.json"
    record = json.loads(path.read_text())
    record["args"]["seed"] = seed
    if seed is None:
        del record["args"]["seed"]
    path.write_text(json.dumps(record))
    argv = ["benchmark", "--tier", "easy", "--learned", f"x={tmp_path / 'mappo_s0'}"]
    assert main([*argv, "--episodes", "1", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert f"args.seed is {seed!r}; expected an integer >= 0" in err and err.count("\n") == 1, err
    assert not (tmp_path / "out").exists()
