"""Training the prey through the command line, against the law and against a trained team."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hunting_env import HuntingConfig, PreyHuntingEnv
from hunting_env.training.runs.policy import LearnedPolicy
from hunting_env.training.runs.resolve import team_policy

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)


def run(*args, check=True):
    return subprocess.run(
        [sys.executable, "-m", "hunting_env.training.train", *args],
        capture_output=True,
        text=True,
        check=check,
    )


TINY = ("--timesteps", "4000", "--eval-episodes", "2", "--no-progress-bar", "--seed", "5")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    pursuers = run("--scenario", "reactive", *TINY, "--out", str(out / "team"))
    assert "trained" in pursuers.stdout
    team = out / "team" / "reactive" / "ppo_s5"
    prey = run("--side", "prey", "--scenario", "reactive", *TINY, "--out", str(out / "prey"))
    assert "trained" in prey.stdout
    against_team = run(
        "--side", "prey", "--pursuers", str(team), "--scenario", "reactive", *TINY,
        "--out", str(out / "prey_vs_team"),
    )  # fmt: skip
    assert "trained" in against_team.stdout, against_team.stderr
    return {
        "prey": out / "prey" / "reactive" / "ppo_prey_s5",
        "prey_vs_team": out / "prey_vs_team" / "reactive" / "ppo_prey_s5",
    }


@pytest.mark.parametrize("name", ["prey", "prey_vs_team"])
def test_a_prey_run_is_complete_and_acts_like_its_model(runs, name):
    folder = runs[name]
    record = json.loads((folder / "run.json").read_text())
    assert record["args"]["side"] == "prey" and record["config"]["prey_mode"] == "agent"
    assert record["timesteps"] >= 4000
    evaluations = np.load(folder / "eval" / "evaluations.npz")
    assert evaluations["successes"].shape[0] >= 1  # the prey's escapes were validated
    policy = LearnedPolicy(folder)
    assert policy.side == "prey"
    # the team by name or run folder, resolved above the environment
    team = team_policy(record["args"]["pursuers"], HuntingConfig(prey_mode="agent"))
    env = PreyHuntingEnv(pursuers=team, obs_version=record["config"]["obs_version"])
    obs, _ = env.reset(seed=0)
    for _ in range(20):
        action = policy(obs[None])
        expected, _ = policy.model.predict(obs[None], deterministic=True)
        assert action.shape == (1, 1) and np.allclose(action, np.clip(expected, -1, 1))
        obs, *_ = env.step(action[0])
    with pytest.raises(ValueError, match="a prey trained against 3 pursuers"):
        policy(np.zeros((1, 19)))


def test_the_side_and_the_team_are_checked(tmp_path):
    out = ("--out", str(tmp_path / "runs"))
    result = run("--side", "cat", *out, check=False)
    assert result.returncode == 2 and "--side 'cat'; allowed: pursuers, prey" in result.stderr
    result = run("--side", "prey", "--pursuers", "nobody", *TINY, *out, check=False)
    assert result.returncode == 2 and "unknown policy 'nobody'" in result.stderr
    result = run("--side", "prey", "--prey", "reactive", *out, check=False)
    assert result.returncode == 2 and "use it with --side pursuers" in result.stderr
    result = run("--prey", "cat", *TINY, *out, check=False)
    assert result.returncode == 2 and "prey='cat' is invalid" in result.stderr
    assert not (tmp_path / "runs").exists()  # a rejected command leaves no run folder


def test_crossplay_plays_every_team_against_every_prey(runs, tmp_path):
    from hunting_env import HuntingConfig
    from hunting_env.baselines import make_policy
    from hunting_env.paper.episodes import play

    out = tmp_path / "crossplay"
    result = subprocess.run(
        [sys.executable, "-m", "hunting_env.cli", "evaluate", "--crossplay",
         "--policy", "cooperative", "--policy", "individual", "--prey", "straight",
         "--learned-prey", f"learned={runs['prey']}", "--episodes", "6", "--out", str(out)],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    rows = json.loads((out / "crossplay.json").read_text())["rows"]
    assert [(r["policy"], r["prey"]) for r in rows] == [
        ("cooperative", "straight"),
        ("cooperative", "learned"),
        ("individual", "straight"),
        ("individual", "learned"),
    ]
    assert (out / "crossplay.png").stat().st_size > 0 and "| cooperative |" in result.stdout
    cfg = HuntingConfig.from_scenario("reactive")
    law = make_policy("cooperative", cfg)
    straight = play(cfg.replace(prey_mode="straight"), law, 6, seed=1_000_000)
    learned = play(cfg, law, 6, seed=1_000_000, prey_policy=LearnedPolicy(runs["prey"]))
    assert rows[0]["success"] == straight.success.mean()
    assert rows[1]["success"] == learned.success.mean()
    refused = subprocess.run(
        [sys.executable, "-m", "hunting_env.cli", "evaluate", "--crossplay", "--prey", "cat",
         "--out", str(tmp_path / "x")],
        capture_output=True, text=True,
    )  # fmt: skip
    assert refused.returncode == 2 and "--prey 'cat'; allowed:" in refused.stderr


def test_a_prey_run_whose_record_contradicts_its_model_is_refused(tmp_path):
    import shutil

    from hunting_env.training.runs.policy import load_run
    from hunting_env.training.runs.record import CheckpointError

    shipped = Path(__file__).resolve().parents[2] / "hunting_env" / "training" / "shipped"
    run = shutil.copytree(shipped / "prey_v1", tmp_path / "p")
    assert load_run(run).obs_size == 23  # version 0 against three pursuers: 2 + 7 x 3
    record = json.loads((run / "run.json").read_text())
    record["config"]["prey_obs_version"] = 1
    (run / "run.json").write_text(json.dumps(record))
    with pytest.raises(CheckpointError, match="says prey_obs_version=1 .* takes 23 inputs"):
        load_run(run)


def test_a_prey_pool_is_fitted_to_its_learned_members():
    from hunting_env.envs.vec_env import HuntingVecEnv
    from hunting_env.training.runs.resolve import prey_policy

    shipped = Path(__file__).resolve().parents[2] / "hunting_env" / "training" / "shipped"
    speed = LearnedPolicy(shipped / "prey_speed_v1")
    pool = prey_policy(f"{shipped / 'prey_speed_v1'},reactive", HuntingConfig())
    assert pool.prey_settings == speed.prey_settings
    env = HuntingVecEnv(scenario="reactive", num_episodes=4, prey=pool)
    env.reset()
    for _ in range(3):  # both members act on the task the learned one trained on
        env.step(np.zeros((env.num_envs, 2)))
    assert env.configs[0].prey_action == speed.prey_settings["prey_action"]
    with pytest.raises(ValueError, match="has an empty member"):
        prey_policy("reactive,", HuntingConfig())
