"""MAPPO and IPPO with memory (hunting_env/training/backends/torchrl/memory.py): the GRU recipe
from the command line, the loss's pass over whole rollouts against the collection's steps, and the
trained run played with its state kept per episode."""

import json

import numpy as np
import pytest
import torch
import yaml
from memory_checks import (
    acts_alike_alone_and_in_slot_4_of_6,
    replays_its_recorded_actions_and_remembers,
)

from hunting_env import HuntingConfig
from hunting_env.baselines.memory import has_memory
from hunting_env.cli import main as cli
from hunting_env.envs.torchrl_env import PURSUER_GROUP
from hunting_env.training.backends.torchrl.models import TorchRLPolicy
from hunting_env.training.backends.torchrl.train import Trainer, load_settings
from hunting_env.training.recipes.hyperparams import (
    HYPERPARAMS_DIR,
    HyperparamError,
    load_hyperparams,
    validation_configs,
)
from hunting_env.training.runs.policy import load_run
from hunting_env.training.train import Args

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    # the shipped recipe by its name, for one rollout (its smallest whole number of agent-steps)
    out = tmp_path_factory.mktemp("gru")
    argv = ["train", "--backend", "torchrl", "--algo", "ippo", "--hyperparams", "ippo_gru"]
    argv += ["--scenario", "reactive", "--timesteps", "2000", "--eval-episodes", "1"]
    assert cli([*argv, "--out", str(out), "--no-progress-bar"]) == 0
    return out / "reactive" / "ippo_s0"


def test_the_gru_recipe_trains_from_the_command_line(run):
    record = json.loads((run / "run.json").read_text())
    memory = {"cell": "gru", "hidden_size": 64, "sequence_length": 32}
    assert record["hyperparams"]["policy_kwargs"]["memory"] == memory
    assert record["timesteps"] == 96 * 256 * 3  # one rollout: 4 configurations x 24 episodes
    policy = load_run(run)
    assert isinstance(policy, TorchRLPolicy) and has_memory(policy)
    out = run.parent / "eval"
    argv = ["evaluate", "--policy", "cooperative", "--learned", f"gru={run}", "--scenario"]
    cli([*argv, "delayed", "--episodes", "2", "--out", str(out)])
    assert "| delayed | gru |" in (out / "results.md").read_text()


def test_a_gru_run_replays_its_recorded_actions_and_remembers(run):
    replays_its_recorded_actions_and_remembers(run)


def test_an_episode_gets_the_same_gru_actions_alone_and_in_slot_4_of_6(run):
    acts_alike_alone_and_in_slot_4_of_6(run)


def tiny_trainer(tmp_path, cell):
    params = load_hyperparams("ippo", "reactive", "ippo_gru")
    params.update(n_envs=3, n_steps=40, batch_size=3 * 40 * 2, n_epochs=1)
    params["env_kwargs"] = {**params["env_kwargs"], "max_cycles": 15}  # episodes end inside
    memory = {"cell": cell, "hidden_size": 8}
    params["policy_kwargs"] = {**params["policy_kwargs"], "memory": memory}
    path = tmp_path / "tiny.yml"
    path.write_text(yaml.safe_dump({"default": params}))
    args = Args(backend="torchrl", algo="ippo", scenario="reactive", hyperparams=str(path))
    return Trainer(args, load_settings("ippo", "reactive", str(path)))


@pytest.mark.parametrize("cell", ["gru", "lstm"])
def test_the_loss_runs_the_memory_over_rollouts_as_the_collection_did(tmp_path, cell):
    trainer = tiny_trainer(tmp_path, cell)
    trainer.collect()  # the second rollout starts from remembered states, not zeros
    data = trainer.collect()
    starts = data.get("is_init").squeeze(-1)
    assert starts[:, 1:].any() and data.get((PURSUER_GROUP, "memory"))[:, 0].abs().sum() > 0
    trainer.actor_module.sequences = True
    with torch.no_grad():
        again = trainer.actor_module(
            data.get((PURSUER_GROUP, "observation")),
            data.get((PURSUER_GROUP, "memory")),
            data.get("is_init"),
        )[0]
    assert torch.allclose(again, data.get((PURSUER_GROUP, "loc")), atol=1e-5)
    # forgetting is what makes them agree: the same pass that never forgets disagrees
    with torch.no_grad():
        never = trainer.actor_module(
            data.get((PURSUER_GROUP, "observation")),
            data.get((PURSUER_GROUP, "memory")),
            torch.zeros_like(data.get("is_init")),
        )[0]
    assert not torch.allclose(never, data.get((PURSUER_GROUP, "loc")), atol=1e-3)
    # and so do the minibatches of sequences of 8 steps, each from its stored memory
    trainer.params["policy_kwargs"]["memory"]["sequence_length"] = 8
    for minibatch in trainer.minibatches(data):
        assert minibatch.shape[1] == 8
        with torch.no_grad():
            loc = trainer.actor_module(
                minibatch.get((PURSUER_GROUP, "observation")),
                minibatch.get((PURSUER_GROUP, "memory")),
                minibatch.get("is_init"),
            )[0]
        assert torch.allclose(loc, minibatch.get((PURSUER_GROUP, "loc")), atol=1e-5)
    losses = trainer.update(data, progress=0.0)
    assert np.isfinite(list(losses.values())).all()


@pytest.mark.parametrize(
    "memory",
    [
        {"cell": "rnn", "hidden_size": 8},
        {"cell": "gru"},
        {"cell": "gru", "hidden_size": 0},
        {"cell": "gru", "hidden_size": 8, "sequence_length": 100},  # not a divisor of 256
        3,
    ],
)
def test_a_bad_memory_setting_names_what_is_allowed(tmp_path, memory):
    params = load_hyperparams("ippo", "reactive", "ippo_gru")
    params["policy_kwargs"] = {**params["policy_kwargs"], "memory": memory}
    path = tmp_path / "bad.yml"
    path.write_text(yaml.safe_dump({"default": params}))
    with pytest.raises(HyperparamError, match=r"policy_kwargs.memory=.*allowed: \{cell: one of"):
        load_settings("ippo", "reactive", str(path))


def test_a_recipe_is_named_without_its_folder():
    assert load_hyperparams("ippo", "mixed", "ippo_gru")["policy_kwargs"]["memory"]["cell"] == "gru"
    with pytest.raises(HyperparamError, match="shipped recipes, by name: .*'ippo_gru'"):
        load_hyperparams("ippo", "mixed", "no_such_recipe")
    assert (HYPERPARAMS_DIR / "ippo_gru.yml").is_file()


def test_validation_plays_the_scenarios_without_the_training_randomisation():
    kwargs = {"sensing_delay_max": 3, "sensing_dropout_max": 0.5, "obs_history": 2}
    straight, delayed = validation_configs(["straight", "delayed"], kwargs)
    assert straight.sensing_delay_range == (0, 0) and straight.obs_history == 2
    assert delayed == HuntingConfig.from_scenario("delayed", obs_history=2)
