"""``hunting-env train --set FIELD=VALUE``: a config change for every training and validation
configuration, over the recipe's env_kwargs and its mixture, checked before any training."""

import json
import subprocess
import sys

import numpy as np
import pytest

from hunting_env.training.recipes.hyperparams import with_changes

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)

RECIPE = (
    "default: {n_timesteps: 100000, n_envs: 2, n_steps: 32, batch_size: 64, n_epochs: 1,\n"
    "  env_kwargs: {obs_version: 1, prey_speed: 12.0},\n"
    "  mixture: {n_pursuers: [3, 4], prey_speed: [10.0, 14.0]}, validation: [straight]}\n"
)
"""A recipe that trains in seconds and mixes the prey's speed."""


def train(*args, check=True):
    return subprocess.run(
        [sys.executable, "-m", "hunting_env.cli", "train", *args],
        capture_output=True,
        text=True,
        check=check,
    )


def test_a_change_overrides_the_recipes_env_kwargs_and_leaves_its_mixture():
    recipe = {
        "env_kwargs": {"prey_speed": 12.0, "obs_version": 1},
        "mixture": {"n_pursuers": [3, 4], "prey_speed": [10.0, 14.0]},
        "n_envs": 2,
    }
    changed = with_changes(recipe, {"prey_speed": 16.0, "prey_action": "turn_and_speed"})
    assert changed["env_kwargs"] == {
        "prey_speed": 16.0,
        "obs_version": 1,
        "prey_action": "turn_and_speed",
    }
    assert changed["mixture"] == {"n_pursuers": [3, 4]} and changed["n_envs"] == 2
    assert recipe["mixture"]["prey_speed"] == [10.0, 14.0]  # the recipe itself is untouched
    assert with_changes(recipe, {}) is recipe


def test_a_run_trains_and_validates_with_its_changes(tmp_path):
    recipe = tmp_path / "small.yml"
    recipe.write_text(RECIPE)
    out = tmp_path / "runs"
    train("--hyperparams", str(recipe), "--scenario", "reactive", "--timesteps", "1",
          "--set", "prey_speed=16", "--set", "sensing_delay=1", "--eval-episodes", "1",
          "--out", str(out), "--no-progress-bar")  # fmt: skip
    record = json.loads((out / "reactive" / "ppo_s0" / "run.json").read_text())
    assert record["args"]["set"] == ["prey_speed=16", "sensing_delay=1"]
    assert record["config"]["prey_speed"] == 16 and record["config"]["sensing_delay"] == 1
    # the mixture's two team sizes, at the one prey speed set
    assert record["train_configs"] == 2
    assert record["hyperparams"]["mixture"] == {"n_pursuers": [3, 4]}
    assert record["hyperparams"]["env_kwargs"]["prey_speed"] == 16
    validation = np.load(out / "reactive" / "ppo_s0" / "eval" / "evaluations.npz")
    assert validation["scenarios"].tolist() == ["straight"]


@pytest.mark.parametrize(
    "setting, message",
    [
        ("prey_speed", "--set 'prey_speed': expected FIELD=VALUE"),
        ("prey_sped=12", "prey_sped"),
        ("prey_speed=-3", "prey_speed=-3"),
        ("prey_action=sprint", "prey_action='sprint'"),
    ],
)
def test_a_bad_change_is_refused_in_one_line_before_training(setting, message, tmp_path):
    result = train("--set", setting, "--out", str(tmp_path), check=False)
    assert result.returncode == 2 and message in result.stderr
    assert "Traceback" not in result.stderr and not list(tmp_path.iterdir())


def test_train_refuses_a_float_version_before_any_work(tmp_path):
    from hunting_env.training.train import main

    out = tmp_path / "runs"
    with pytest.raises(SystemExit) as stop:  # the options are checked as they are parsed
        main(["--set", "obs_version=1.0", "--timesteps", "1", "--out", str(out)])
    assert stop.value.code == 2
    assert not out.exists()


@pytest.mark.parametrize(
    "setting, message",
    [
        ("learning_rate: fast", "learning_rate='fast'; allowed: a number > 0"),
        ("n_steps: 0", "n_steps=0; allowed: an integer >= 1"),
        ("batch_size: 0", "batch_size=0; allowed: an integer >= 1"),
        ("n_epochs: -1", "n_epochs=-1; allowed: an integer >= 1"),
        ("normalize: {clip: 3}", "normalize has unknown key(s) ['clip']"),
        ("policy: CnnPolicy", "policy='CnnPolicy'; allowed: ['MlpPolicy', 'MlpLstmPolicy']"),
        ("gamma: 1.5", "gamma=1.5; allowed: a number > 0.0 and <= 1.0"),
        ("n_steps: [32", "is not valid YAML at line 5, column 1"),
    ],
)
def test_a_recipes_bad_value_is_one_line_naming_its_key_before_any_work(setting, message, tmp_path):
    recipe = tmp_path / "ppo.yml"
    recipe.write_text(f"default:\n  n_timesteps: 1000\n  n_envs: 2\n  {setting}\n")
    out = tmp_path / "runs"
    result = train("--hyperparams", str(recipe), "--out", str(out), check=False)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr and result.stderr.count("\n") == 1, result.stderr
    assert "Traceback" not in result.stderr and not out.exists()


def test_a_task_trains_with_the_recipe_section_of_its_scenario(tmp_path):
    # mixed-team's robots are four of two kinds: the default section's n_pursuers mixture
    # does not fit them, the mixed_team section does
    out = tmp_path / "runs"
    result = train(
        "--task", "mixed-team", "--timesteps", "1", "--eval-episodes", "1", "--out", str(out)
    )
    record = json.loads((out / "mixed-team" / "ppo_s0" / "run.json").read_text())
    assert record["hyperparams"]["validation"] == ["mixed_team"]
    assert record["args"]["scenario"] == "mixed-team" and result.returncode == 0


def test_a_task_with_a_learned_prey_trains_against_that_prey(tmp_path):
    out = tmp_path / "runs"
    task = "reactive-learned-prey-speed"
    result = train("--task", task, "--timesteps", "1", "--eval-episodes", "1", "--out", str(out))
    assert result.returncode == 0, result.stderr
    record = json.loads((out / task / "ppo_s0" / "run.json").read_text())
    assert record["args"]["prey"].endswith("shipped/prey_speed_v1")
    assert record["hyperparams"]["env_kwargs"]["prey_mode"] == "agent"


def test_a_tasks_own_changes_are_not_varied_by_the_recipes_mixture():
    from hunting_env.training.recipes.arguments import parse_args

    args = parse_args(["--task", "mixed-team-prey-14.5"])
    params = with_changes({"env_kwargs": {}, "mixture": {"prey_speed": [10, 14]}}, args.changes)
    assert params["env_kwargs"]["prey_speed"] == 14.5 and "prey_speed" not in params["mixture"]


def test_evaluate_plays_a_task_against_its_learned_prey(tmp_path):
    from hunting_env.baselines import CooperativeLyapunovPolicy
    from hunting_env.config.suites import task_config
    from hunting_env.paper.episodes import play
    from hunting_env.training.evaluate import evaluate
    from hunting_env.training.evaluation.scoring import load_policies
    from hunting_env.training.recipes.arguments import EVAL_SEED
    from hunting_env.training.runs.resolve import task_prey

    task = "arena-learned-prey-20"
    row = evaluate(load_policies(["cooperative"], []), [task], episodes=6)[0]
    cfg = task_config(task)
    alone = play(
        cfg, CooperativeLyapunovPolicy(cfg), 6, EVAL_SEED, prey_policy=task_prey(task, cfg)
    )
    assert row["scenario"] == task and row["success"] == alone.success.mean()
    assert row["collisions"] == alone.collisions.mean()  # the same episodes, the same prey
