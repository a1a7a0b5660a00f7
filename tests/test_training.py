"""Training, the run folder, reloading a run, and evaluation, through their command lines."""

import json
import subprocess
import sys

import numpy as np
import pytest

from hunting_env import HuntingConfig
from training.hyperparams import HyperparamError, load_hyperparams
from training.policy import CheckpointError, LearnedPolicy
from training.stats import iqm, stratified_bootstrap, wilson_interval


def run(*args, check=True):
    return subprocess.run(
        [sys.executable, "-m", *args], capture_output=True, text=True, check=check
    )


TINY_RUN = (
    "training.train",
    "--algo",
    "ppo",
    "--scenario",
    "reactive",
    "--seed",
    "3",
    "--timesteps",
    "4000",
    "--eval-episodes",
    "2",
    "--out",
)
"""A few thousand PPO steps; the output folder follows."""


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    result = run(
        *TINY_RUN,
        str(out),
        "--no-progress-bar",
    )
    assert "trained" in result.stdout
    return out / "reactive" / "ppo_s3"


def test_training_writes_a_complete_run(tiny_run):
    for name in ("model.zip", "vecnormalize.pkl", "run.json", "eval/evaluations.npz"):
        assert (tiny_run / name).is_file(), name
    assert list((tiny_run / "checkpoints").glob("*.zip")) and list((tiny_run / "tb").iterdir())
    record = json.loads((tiny_run / "run.json").read_text())
    assert record["args"]["seed"] == 3 and record["timesteps"] >= 4000
    assert record["config"]["prey_mode"] == "reactive"
    assert np.load(tiny_run / "eval" / "evaluations.npz")["successes"].shape[1] == 6


def test_reloaded_run_acts_like_the_saved_model(tiny_run):
    from stable_baselines3 import PPO

    policy = LearnedPolicy(tiny_run)
    obs = np.random.default_rng(0).uniform(-1, 1, (5, 3, 12)).astype(np.float32)
    actions = policy(obs)
    assert actions.shape == (5, 3, 2) and np.isfinite(actions).all()
    model = PPO.load(tiny_run / "model.zip", device="cpu")
    normalised = policy.normalizer.normalize_obs(obs.reshape(-1, 12))
    expected, _ = model.predict(normalised, deterministic=True)
    assert np.allclose(actions.reshape(-1, 2), np.clip(expected, -1, 1))


def test_same_seed_same_run(tiny_run, tmp_path):
    run(
        *TINY_RUN,
        str(tmp_path),
        "--no-progress-bar",
    )
    obs = np.random.default_rng(1).uniform(-1, 1, (40, 12)).astype(np.float32)
    again = LearnedPolicy(tmp_path / "reactive" / "ppo_s3")
    assert np.array_equal(LearnedPolicy(tiny_run)(obs), again(obs))


def test_evaluation_table_for_two_policies(tiny_run, tmp_path):
    result = run(
        "training.evaluate",
        "--policy",
        "cooperative",
        "--learned",
        f"ppo={tiny_run}",
        "--scenario",
        "straight",
        "--episodes",
        "4",
        "--out",
        str(tmp_path),
    )
    assert "| straight | cooperative |" in result.stdout and "| straight | ppo |" in result.stdout
    rows = json.loads((tmp_path / "results.json").read_text())["rows"]
    assert {r["policy"] for r in rows} == {"cooperative", "ppo"}
    assert all(r["episodes"] == 4 for r in rows)
    cooperative = next(r for r in rows if r["policy"] == "cooperative")
    assert cooperative["success"] == 1.0 and cooperative["capture_time"] < 50
    assert (tmp_path / "results.csv").read_text().startswith("policy,scenario")
    assert (tmp_path / "success.png").is_file() and (tmp_path / "learning_curves.png").is_file()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--scenario", "nowhere"], "unknown scenario 'nowhere'"),
        (["--learned", "x=/no/such/run*"], "no training run matches"),
        (["--policy", "teleport"], "unknown policy 'teleport'"),
    ],
)
def test_evaluation_user_errors_are_one_line(args, message, tmp_path):
    result = run("training.evaluate", *args, "--out", str(tmp_path), check=False)
    assert result.returncode == 2 and message in result.stderr and "Traceback" not in result.stderr


def test_training_user_errors_are_one_line(tmp_path):
    bad = tmp_path / "bad.yml"
    bad.write_text("default: {n_timesteps: -3, n_envs: 2}\n")
    result = run("training.train", "--hyperparams", str(bad), "--out", str(tmp_path), check=False)
    assert result.returncode == 2 and "n_timesteps=-3" in result.stderr
    result = run("training.train", "--algo", "dqn", check=False)
    assert result.returncode == 2 and "--algo 'dqn'" in result.stderr


def test_hyperparameter_files(tmp_path):
    assert load_hyperparams("ppo", "reactive")["n_envs"] >= 1
    assert load_hyperparams("sac", "straight")["policy"] == "MlpPolicy"
    with pytest.raises(HyperparamError, match="does not exist"):
        load_hyperparams("ppo", "reactive", tmp_path / "missing.yml")
    broken = tmp_path / "broken.yml"
    broken.write_text("default: [unclosed\n")
    with pytest.raises(HyperparamError, match="not valid YAML"):
        load_hyperparams("ppo", "reactive", broken)
    odd = tmp_path / "odd.yml"
    odd.write_text("default: {n_timesteps: 10, n_envs: 1, policy_kwargs: {activation_fn: swish}}\n")
    with pytest.raises(HyperparamError, match="activation_fn='swish'"):
        load_hyperparams("ppo", "reactive", odd)


def test_truncated_and_foreign_checkpoints(tiny_run, tmp_path):
    with pytest.raises(CheckpointError, match="not a training run"):
        LearnedPolicy(tmp_path)
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "run.json").write_text((tiny_run / "run.json").read_text())
    (broken / "model.zip").write_bytes((tiny_run / "model.zip").read_bytes()[:500])
    with pytest.raises(CheckpointError, match="cannot be loaded"):
        LearnedPolicy(broken)


def test_interval_estimates():
    low, high = wilson_interval(50, 100)
    assert low < 0.5 < high and high - low == pytest.approx(0.192, abs=0.01)
    assert wilson_interval(0, 10)[0] == 0.0
    assert iqm([1, 2, 3, 4]) == pytest.approx(2.5)
    assert iqm([0, 1, 1, 1, 1, 1, 1, 100]) == pytest.approx(1.0)
    point, low, high = stratified_bootstrap(
        [np.ones(10), np.zeros(10), np.ones(10) * 0.5], reps=300
    )
    assert low <= point <= high and 0 <= low and high <= 1


def test_training_scenario_config_is_the_named_one():
    assert HuntingConfig.from_scenario("mixed").prey_mode == "mixed"


def test_checkpoints_are_whole_and_a_run_resumes(tmp_path):
    out = tmp_path / "runs"
    common = [
        "--scenario",
        "straight",
        "--eval-episodes",
        "1",
        "--out",
        str(out),
        "--no-progress-bar",
        "--checkpoints",
        "2",
    ]
    run("training.train", "--timesteps", "3000", *common)
    folder = out / "straight" / "ppo_s0"
    leftovers = [p.name for p in folder.rglob(".*") if p.is_file()]
    assert leftovers == []  # no temporary file left behind
    first = json.loads((folder / "run.json").read_text())["timesteps"]
    result = run("training.train", "--timesteps", "20000", "--resume", *common)
    assert "resuming from" in result.stdout
    # PPO collects whole rollouts of 128 steps x 96 slots
    assert json.loads((folder / "run.json").read_text())["timesteps"] >= 20000 > first
    with pytest.raises(subprocess.CalledProcessError):
        run("training.train", "--timesteps", "6000", "--resume", "--seed", "5", *common)


def test_shipped_policy_reproduces_its_recorded_actions():
    from training import SHIPPED_POLICY

    record = np.load(SHIPPED_POLICY / "recorded_actions.npz")
    policy = LearnedPolicy(SHIPPED_POLICY)
    assert policy.record["args"]["scenario"] == "mixed" and policy.record["timesteps"] >= 5_000_000
    actions = policy(record["observations"])
    assert actions.shape == record["actions"].shape == (8, 3, 2)
    assert np.allclose(actions, record["actions"], atol=1e-5)
