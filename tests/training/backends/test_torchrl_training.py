"""MAPPO and IPPO in TorchRL (hunting_env/training/backends/torchrl/train.py): the command, resume,
the policy."""

import json
import re
import shutil

import numpy as np
import pytest
import torch
import yaml

from hunting_env.cli import main as cli
from hunting_env.envs.torchrl_env import HuntingTorchRLEnv
from hunting_env.training.backends.torchrl.models import TorchRLPolicy, make_critic
from hunting_env.training.backends.torchrl.train import Trainer, load_settings
from hunting_env.training.recipes.hyperparams import HyperparamError
from hunting_env.training.runs.policy import CheckpointError, load_run
from hunting_env.training.train import Args

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)

TINY = {
    "n_timesteps": 1000,
    "n_envs": 2,
    "env_kwargs": {"n_pursuers": 3, "obs_version": 1, "max_cycles": 30},
    "tolerance_curriculum": {"start_factor": 3.0, "until": 500},
    "mixture": {"prey_mode": ["straight", "reactive"]},
    "validation": ["straight", "random"],
    "n_steps": 8,
    "batch_size": 48,
    "n_epochs": 2,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "learning_rate": {"schedule": "linear", "initial": 3.0e-4, "final": 1.0e-4},
    "clip_range": 0.2,
    "ent_coef": 0.005,
    "vf_coef": 0.5,
    "max_grad_norm": 0.5,
    "normalize": {"norm_reward": True, "gamma": 0.99},
    "policy_kwargs": {"net_arch": [16, 16], "activation_fn": "tanh", "log_std_init": -0.5},
}
PER_ITERATION = 2 * 2 * 8 * 3  # configs x episodes x n_steps x pursuers


def tiny_file(tmp_path, **changes):
    path = tmp_path / "tiny.yml"
    path.write_text(yaml.safe_dump({"default": {**TINY, **changes}}))
    return str(path)


def train(tmp_path, algo, *extra):
    argv = ["train", "--backend", "torchrl", "--algo", algo, "--hyperparams", tiny_file(tmp_path)]
    argv += ["--out", str(tmp_path / "runs"), "--no-progress-bar", "--eval-episodes", "2"]
    return cli([*argv, *extra])


@pytest.mark.parametrize("algo", ["mappo", "ippo"])
def test_one_iteration_through_the_command_then_resume(tmp_path, algo):
    assert train(tmp_path, algo, "--timesteps", str(PER_ITERATION)) == 0
    run = tmp_path / "runs" / "mixed" / f"{algo}_s0"
    record = json.loads((run / "run.json").read_text())
    assert record["timesteps"] == PER_ITERATION and record["args"]["backend"] == "torchrl"
    assert (run / "tb").is_dir() and list((run / "checkpoints").glob("ckpt_*_steps.pt"))
    first = TorchRLPolicy(run)
    obs = np.random.default_rng(0).uniform(-1, 1, (5, 3, first.obs_size)).astype(np.float32)
    before = first(obs)

    assert train(tmp_path, algo, "--timesteps", str(2 * PER_ITERATION), "--resume") == 0
    record = json.loads((run / "run.json").read_text())
    assert record["timesteps"] == 2 * PER_ITERATION
    log = np.load(run / "eval" / "evaluations.npz")
    assert list(log["timesteps"]) == [PER_ITERATION, 2 * PER_ITERATION]
    assert log["successes"].shape == (2, 4) and list(log["scenarios"]) == ["straight", "random"]
    after = load_run(run)  # the dispatcher picks the TorchRL policy from run.json
    assert isinstance(after, TorchRLPolicy)
    actions = after(obs)
    assert actions.shape == (5, 3, 2) and np.all(np.abs(actions) <= 1)
    assert not np.array_equal(actions, before)  # the resumed iteration learned


def test_the_same_seed_trains_the_same_weights(tmp_path):
    weights = []
    for name in ("a", "b"):
        out = tmp_path / name
        argv = ["--timesteps", str(PER_ITERATION), "--out", str(out)]
        assert train(tmp_path, "mappo", *argv) == 0
        saved = torch.load(out / "mixed" / "mappo_s0" / "model.pt", weights_only=True)
        weights.append(saved["actor"])
    for key, value in weights[0].items():
        assert torch.equal(value, weights[1][key]), key


def test_collection_samples_actions_and_an_update_moves_the_actor(tmp_path):
    params = load_settings("mappo", "mixed", tiny_file(tmp_path))
    trainer = Trainer(Args(backend="torchrl", algo="mappo"), params)
    data = trainer.collect()
    assert data.shape == (4, 8)
    loc, action = data["pursuer", "loc"], data["pursuer", "action"]
    assert not torch.allclose(loc, action)  # explored, not the mean action
    before = [p.detach().clone() for p in trainer.actor.parameters()]
    trainer.update(data, progress=0.0)
    moved = [not torch.equal(a, b) for a, b in zip(before, trainer.actor.parameters())]
    assert all(moved)


def test_mappos_critic_reads_the_state_and_ippos_the_observation():
    env = HuntingTorchRLEnv(num_envs=2, seed=0, n_pursuers=3)
    td = env.reset()
    obs_size, state_size = 12, env.observation_spec["state"].shape[-1]
    net = TINY["policy_kwargs"]
    mappo = make_critic("mappo", obs_size, state_size, 3, net)
    ippo = make_critic("ippo", obs_size, state_size, 3, net)
    changed = td.clone()
    changed["pursuer", "observation"] = td["pursuer", "observation"] + 1.0
    for critic, reads_observation in ((mappo, False), (ippo, True)):
        value = critic(td.clone())["pursuer", "state_value"]
        assert value.shape == (2, 3, 1)
        other = critic(changed.clone())["pursuer", "state_value"]
        assert (not torch.equal(value, other)) == reads_observation
    changed = td.clone()
    changed["state"] = td["state"] + 1.0
    assert not torch.equal(
        mappo(changed)["pursuer", "state_value"], mappo(td)["pursuer", "state_value"]
    )


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"mixture": {"n_pursuers": [3, 4]}}, "one team size"),
        ({"n_epochs": "five"}, "n_epochs"),
        ({"target_kl": 0.01}, "unknown key"),
        ({"policy_kwargs": {"net_arch": [8]}}, "policy_kwargs"),
    ],
)
def test_bad_hyperparameters_name_the_key(tmp_path, changes, message):
    with pytest.raises(HyperparamError, match=message):
        load_settings("mappo", "mixed", tiny_file(tmp_path, **changes))


def test_the_command_refuses_what_the_backend_does_not_have(tmp_path, capsys):
    for argv, message in (
        (["--algo", "ppo"], "allowed mappo, ippo"),
        (["--algo", "ippo", "--side", "prey"], "trains the pursuers"),
    ):
        with pytest.raises(SystemExit) as exit_info:
            cli(["train", "--backend", "torchrl", *argv])
        assert exit_info.value.code == 2 and message in capsys.readouterr().err
    assert train(tmp_path, "ippo", "--resume") == 2
    assert "no checkpoint" in capsys.readouterr().err


def test_a_damaged_run_is_refused_with_its_path(tmp_path):
    assert train(tmp_path, "ippo", "--timesteps", str(PER_ITERATION)) == 0
    run = tmp_path / "runs" / "mixed" / "ippo_s0"
    policy = TorchRLPolicy(run)
    with pytest.raises(ValueError, match="observations of size"):
        policy(np.zeros((2, 3, 12), dtype=np.float32))  # version 0
    (run / "model.pt").write_bytes(b"not a model")
    with pytest.raises(CheckpointError, match="model.pt cannot be loaded"):
        TorchRLPolicy(run)
    for checkpoint in (run / "checkpoints").glob("*.pt"):  # truncated: --resume says so
        checkpoint.write_bytes(checkpoint.read_bytes()[:300])
    assert train(tmp_path, "ippo", "--timesteps", str(2 * PER_ITERATION), "--resume") == 2


def test_the_return_normaliser_divides_by_the_running_return_std_as_vecnormalize():
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    from hunting_env.training.backends.torchrl.train import ReturnNormalizer

    rng = np.random.default_rng(0)
    rewards = rng.normal(-3.0, 2.0, (2, 6, 3, 1)).astype(np.float32)
    done = np.zeros((2, 6, 3, 1), dtype=bool)
    done[0, 2] = True  # slot 0's episode ends at step 2: its return restarts
    normalizer = ReturnNormalizer(gamma=0.9)
    out = normalizer(torch.from_numpy(rewards), torch.from_numpy(done)).numpy()
    statistics, returns = RunningMeanStd(shape=()), np.zeros((2, 3, 1))
    for t in range(6):  # VecNormalize's own loop, written out
        returns = returns * 0.9 + rewards[:, t]
        statistics.update(returns.reshape(-1))
        returns[done[:, t]] = 0.0
    expected = np.clip(rewards / np.sqrt(statistics.var + 1e-8), -10, 10)
    np.testing.assert_allclose(out, expected, rtol=1e-6)
    np.testing.assert_array_equal(normalizer.returns, returns)


def test_a_new_actor_acts_near_zero_and_explores_by_its_noise():
    from hunting_env.training.backends.torchrl.models import actor_network

    network = actor_network(19, {**TINY["policy_kwargs"], "net_arch": [64, 64]})
    obs = torch.from_numpy(np.random.default_rng(0).uniform(-3, 3, (256, 19)).astype(np.float32))
    loc, scale = network(obs)
    assert loc.abs().max() < 0.1  # SB3's 0.01 gain on the last layer
    assert torch.allclose(scale, torch.full_like(scale, float(np.exp(-0.5))))
    layers = [m for m in network.modules() if isinstance(m, torch.nn.Linear)]
    weight = layers[0].weight.detach()  # orthogonal columns, gain sqrt(2)
    np.testing.assert_allclose((weight.T @ weight).numpy(), 2 * np.eye(19), atol=1e-5)


KWARGS = "hyperparams.policy_kwargs"


@pytest.fixture(scope="module")
def trained_ippo(tmp_path_factory):
    """One tiny IPPO run, trained once for the tests that damage copies of it."""
    folder = tmp_path_factory.mktemp("ippo")
    assert train(folder, "ippo", "--timesteps", str(PER_ITERATION)) == 0
    return folder / "runs" / "mixed" / "ippo_s0"


@pytest.mark.parametrize(
    "damage, message",
    [
        ({"net_arch": "wide"}, f"{KWARGS}.net_arch is 'wide'; allowed: a list of layer widths"),
        ({"net_arch": [-1]}, f"{KWARGS}.net_arch is [-1]"),
        ({"activation_fn": "gelu"}, f"{KWARGS}.activation_fn is 'gelu'"),
        ({"memory": "gru"}, f"{KWARGS}.memory is 'gru'"),
        ({"memory": {"cell": "gru"}}, f"{KWARGS}.memory.hidden_size is None"),
        ({"memory": {"cell": "rnn", "hidden_size": 8}}, f"{KWARGS}.memory.cell is 'rnn'"),
        ({"obs_size": -1}, "obs_size is -1; allowed: an integer >= 1"),
    ],
)
def test_a_damaged_record_is_a_checkpoint_error_naming_the_field(
    tmp_path, trained_ippo, damage, message
):
    run = shutil.copytree(trained_ippo, tmp_path / "ippo_s0")
    record = json.loads((run / "run.json").read_text())
    if "obs_size" in damage:
        record.update(damage)
    else:
        record["hyperparams"]["policy_kwargs"].update(damage)
    (run / "run.json").write_text(json.dumps(record))
    with pytest.raises(CheckpointError, match=re.escape(message)):
        load_run(run)


def test_a_budget_below_one_iteration_says_it_was_rounded_up(tmp_path, capsys):
    assert train(tmp_path, "ippo", "--timesteps", "1") == 0
    out = capsys.readouterr().out
    assert f"training {PER_ITERATION} agent-steps: 1 rounded up to one rollout" in out
