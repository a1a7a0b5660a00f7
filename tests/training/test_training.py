"""Training, the run folder, reloading a run, and evaluation, through their command lines."""

import json
import subprocess
import sys

import numpy as np
import pytest

from hunting_env import HuntingConfig
from hunting_env.training.evaluation.stats import iqm_interval, wilson_interval
from hunting_env.training.recipes.hyperparams import HyperparamError, load_hyperparams
from hunting_env.training.runs.policy import CheckpointError, LearnedPolicy

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)


def run(*args, check=True):
    return subprocess.run(
        [sys.executable, "-m", *args], capture_output=True, text=True, check=check
    )


TINY_RUN = (
    "hunting_env.training.train",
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
    # the final recipe: version-1 observations over 4 team sizes x 2 prey x 2 prey speeds
    assert record["config"]["obs_version"] == 1 and record["train_configs"] == 16
    log = np.load(tiny_run / "eval" / "evaluations.npz")
    # 2 validation episodes of each of the 4 validation scenarios, 3 pursuer slots each
    assert log["successes"].shape[1] == 2 * 4 * 3
    assert len(log["walltime"]) == len(log["timesteps"]) and np.all(np.diff(log["walltime"]) > 0)
    # a success rate per validation scenario; with equal counts, their mean is the overall rate
    assert list(log["scenarios"]) == ["straight", "reactive", "reactive_noisy", "random"]
    assert log["scenario_successes"].shape == (len(log["timesteps"]), 4)
    assert np.allclose(log["scenario_successes"].mean(axis=1), log["successes"].mean(axis=1))


def test_reloaded_run_acts_like_the_saved_model(tiny_run):
    from stable_baselines3 import PPO

    policy = LearnedPolicy(tiny_run)
    obs = np.random.default_rng(0).uniform(-1, 1, (5, 3, 19)).astype(np.float32)
    actions = policy(obs)
    assert actions.shape == (5, 3, 2) and np.isfinite(actions).all()
    assert policy.obs_version == 1
    with pytest.raises(ValueError, match="obs_version=1"):
        policy(obs[..., :12])
    model = PPO.load(tiny_run / "model.zip", device="cpu")
    normalised = policy.normalizer.normalize_obs(obs.reshape(-1, 19))
    expected, _ = model.predict(normalised, deterministic=True)
    assert np.allclose(actions.reshape(-1, 2), np.clip(expected, -1, 1))


def test_same_seed_same_run(tiny_run, tmp_path):
    run(
        *TINY_RUN,
        str(tmp_path),
        "--no-progress-bar",
    )
    obs = np.random.default_rng(1).uniform(-1, 1, (40, 19)).astype(np.float32)
    again = LearnedPolicy(tmp_path / "reactive" / "ppo_s3")
    assert np.array_equal(LearnedPolicy(tiny_run)(obs), again(obs))


def test_evaluation_table_for_two_policies(tiny_run, tmp_path):
    result = run(
        "hunting_env.training.evaluate",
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
    result = run("hunting_env.training.evaluate", *args, "--out", str(tmp_path), check=False)
    assert result.returncode == 2 and message in result.stderr and "Traceback" not in result.stderr


def test_training_user_errors_are_one_line(tmp_path):
    bad = tmp_path / "bad.yml"
    bad.write_text("default: {n_timesteps: -3, n_envs: 2}\n")
    result = run(
        "hunting_env.training.train", "--hyperparams", str(bad), "--out", str(tmp_path), check=False
    )
    assert result.returncode == 2 and "n_timesteps=-3" in result.stderr
    result = run("hunting_env.training.train", "--algo", "dqn", check=False)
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


def _damaged_copy(tiny_run, folder):
    import shutil

    shutil.copytree(tiny_run, folder, ignore=shutil.ignore_patterns("checkpoints", "tb"))
    return folder


def test_damaged_run_folders_fail_at_load_time(tiny_run, tmp_path):
    import pickle

    from hunting_env.training import SHIPPED_POLICY_V0

    record = json.loads((tiny_run / "run.json").read_text())
    nameless = _damaged_copy(tiny_run, tmp_path / "nameless")
    (nameless / "run.json").write_text(
        json.dumps({**record, "args": {"algo": "ppo", "scenario": None}})
    )
    with pytest.raises(CheckpointError, match="args.scenario is None"):
        LearnedPolicy(nameless)
    foreign = _damaged_copy(tiny_run, tmp_path / "foreign")
    (foreign / "vecnormalize.pkl").write_bytes(pickle.dumps(7))
    with pytest.raises(CheckpointError, match="holds a int, not VecNormalize"):
        LearnedPolicy(foreign)
    other_size = _damaged_copy(tiny_run, tmp_path / "other_size")
    # statistics of 12-value observations beside a model of 19-value ones
    (other_size / "vecnormalize.pkl").write_bytes(
        (SHIPPED_POLICY_V0 / "vecnormalize.pkl").read_bytes()
    )
    with pytest.raises(CheckpointError, match=r"shape \(12,\); the model takes \(19,\)"):
        LearnedPolicy(other_size)
    missing = _damaged_copy(tiny_run, tmp_path / "missing")
    (missing / "vecnormalize.pkl").unlink()
    with pytest.raises(CheckpointError, match="vecnormalize.pkl does not exist"):
        LearnedPolicy(missing)


def test_interval_estimates():
    low, high = wilson_interval(50, 100)
    assert low < 0.5 < high and high - low == pytest.approx(0.192, abs=0.01)
    assert wilson_interval(0, 10)[0] == 0.0
    # rliable's IQM trims a quarter from each end: the outliers 0 and 100 do not count
    point, low, high = iqm_interval([0, 1, 1, 1, 1, 1, 1, 100], reps=300)
    assert point == pytest.approx(1.0) and low <= point <= high
    point, low, high = iqm_interval([1.0, 0.0, 0.5], reps=300)
    assert low <= point <= high and 0 <= low < high <= 1


def test_training_scenario_config_is_the_named_one():
    assert HuntingConfig.from_scenario("mixed").prey_mode == "mixed"


SMALL_RECIPE = (
    "default: {n_timesteps: 100000, n_envs: 2, n_steps: 32, batch_size: 64, n_epochs: 1,\n"
    "  env_kwargs: {obs_version: 1, terminate_on_capture: false, reward_version: 1,\n"
    "    capture_bonus: 0.0},\n"
    "  mixture: {n_pursuers: [3, 4]}, validation: [straight], stages: [1500],\n"
    "  learning_rate: {schedule: linear, initial: 3.0e-4, final: 1.5e-5}}\n"
)
"""The final recipe's form at a size that trains in seconds: 14 slots, rollouts of 448."""


def test_checkpoints_are_whole_and_a_run_resumes(tmp_path):
    out = tmp_path / "runs"
    recipe = tmp_path / "small.yml"
    recipe.write_text(SMALL_RECIPE)
    common = [
        "--hyperparams",
        str(recipe),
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
    run("hunting_env.training.train", "--timesteps", "3000", *common)
    folder = out / "straight" / "ppo_s0"
    leftovers = [p.name for p in folder.rglob(".*") if p.is_file()]
    assert leftovers == []  # no temporary file left behind
    first_record = json.loads((folder / "run.json").read_text())
    first, first_seconds = first_record["timesteps"], first_record["train_seconds"]
    logged = np.load(folder / "eval" / "evaluations.npz")["timesteps"]
    result = run("hunting_env.training.train", "--timesteps", "20000", "--resume", *common)
    assert "resuming from" in result.stdout
    record = json.loads((folder / "run.json").read_text())
    # the validation log goes on from where it was, it is not started afresh
    resumed_log = np.load(folder / "eval" / "evaluations.npz")["timesteps"]
    assert np.array_equal(resumed_log[:3], logged[:3]) and resumed_log.max() > logged.max()
    # whole rollouts up to the count asked for, never past it (the recipe's, of 448)
    assert 20000 - 448 < record["timesteps"] <= 20000 and record["timesteps"] > first
    assert first <= 3000 and (record["timesteps"] - first) % 448 == 0
    # the wall-clock of a resumed run counts the time before the resume too
    assert record["train_seconds"] > first_seconds
    with pytest.raises(subprocess.CalledProcessError):
        run("hunting_env.training.train", "--timesteps", "6000", "--resume", "--seed", "5", *common)


def test_two_seeds_train_side_by_side_from_one_command(tmp_path):
    recipe = tmp_path / "small.yml"
    recipe.write_text(SMALL_RECIPE)
    out = tmp_path / "runs"
    result = run(
        "hunting_env.training.train",
        "--seeds",
        "4",
        "5",
        "--jobs",
        "2",
        "--hyperparams",
        str(recipe),
        "--timesteps",
        "900",
        "--eval-episodes",
        "1",
        "--out",
        str(out),
    )
    assert result.stdout.count("finished with exit code 0") == 2
    records = [json.loads((out / "mixed" / f"ppo_s{s}" / "run.json").read_text()) for s in (4, 5)]
    assert [r["args"]["seed"] for r in records] == [4, 5]
    assert all("trained" in (out / "mixed" / f"ppo_s{s}" / "train.log").read_text() for s in (4, 5))


def test_hold_metric_separates_a_team_that_holds_from_one_that_touches():
    from hunting_env.baselines import POLICIES
    from hunting_env.training.evaluate import HOLD_SECONDS, play

    cfg = HuntingConfig.from_scenario("straight")
    law = POLICIES["cooperative"](cfg)
    holding = play(cfg, law, episodes=4)
    assert holding.success.all() and np.all(holding.hold >= 0.9)
    capture_steps = np.rint(holding.capture_time / cfg.dt).astype(int)

    class TouchAndGo:
        """The law until the capture, then hard turns: it touches the ring once."""

        calls = 0

        def __call__(self, obs):
            self.calls += 1
            actions = law(obs)
            actions[self.calls > capture_steps] = [1.0, 1.0]
            return actions

    touching = play(cfg, TouchAndGo(), episodes=4)
    assert np.array_equal(touching.capture_time, holding.capture_time)
    assert touching.success.all() and np.all(touching.hold < 0.5)
    assert HOLD_SECONDS == 10.0
    never = play(cfg, POLICIES["pure_pursuit"](cfg), episodes=2)
    assert not never.success.any() and np.isnan(never.hold).all()


def test_a_tiny_budget_saves_and_evaluates_once_a_rollout_at_most(tmp_path):
    recipe = tmp_path / "small.yml"
    recipe.write_text(SMALL_RECIPE)
    out = tmp_path / "runs"
    result = run(
        "hunting_env.training.train",
        "--hyperparams",
        str(recipe),
        "--timesteps",
        "1",
        "--eval-episodes",
        "1",
        "--out",
        str(out),
        "--no-progress-bar",
    )
    # one agent-step asked for: the run trains one rollout, and says it rounded up
    assert "training 448 agent-steps: 1 rounded up to one rollout of 448" in result.stdout
    folder = out / "mixed" / "ppo_s0"
    # one rollout of 32 steps x 14 slots: one checkpoint and one evaluation, not one per step
    assert len(list((folder / "checkpoints").glob("rl_model_*_steps.zip"))) == 1
    assert len(np.load(folder / "eval" / "evaluations.npz")["timesteps"]) == 1


def test_evaluate_checks_its_output_folder_before_the_work(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder\n")
    result = run(
        "hunting_env.training.evaluate",
        "--scenario",
        "straight",
        "--out",
        str(blocker / "out"),
        check=False,
    )
    assert result.returncode == 2 and "cannot write there" in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"config": {"obs_version": None}}, "config.obs_version is None"),
        ({"config": {"obs_version": "one"}}, "config.obs_version is 'one'"),
        ({"config": {"obs_last_actions": None}}, "config.obs_last_actions is None"),
        ({"config": None}, "'config' is None"),
        ({"args": {"side": 7}}, "args.side is 7"),
        ({"config": {"obs_version": 0}}, "describes an observation of 12 fields"),
    ],
)
def test_damaged_run_records_name_the_field(tiny_run, tmp_path, change, message):
    from hunting_env.training.evaluate import main

    record = json.loads((tiny_run / "run.json").read_text())
    for section, values in change.items():
        if values is None:
            record[section] = None
        else:
            record[section] = {**record[section], **values}
    record.pop("observation_fields", None)  # as records written before 0.4
    damaged = _damaged_copy(tiny_run, tmp_path / "damaged")
    (damaged / "run.json").write_text(json.dumps(record))
    with pytest.raises(CheckpointError, match=message):
        LearnedPolicy(damaged)
    out = tmp_path / "eval"
    args = ["--learned", f"x={damaged}", "--scenario", "reactive", "--episodes", "1"]
    assert main([*args, "--out", str(out)]) == 2  # one line, no traceback
    assert not out.exists()  # nothing written for a rejected command
