"""Worst-case capture from the command line: a best-response prey trained against a frozen
team, per seed, and the team's capture rate against it, as the table and JSON report it."""

import json

import numpy as np
import pytest

from hunting_env import HuntingConfig
from hunting_env.baselines import CooperativeLyapunovPolicy
from hunting_env.cli import main as cli
from hunting_env.paper.episodes import play
from hunting_env.training.evaluation.best_response import prey_recipe
from hunting_env.training.runs.policy import LearnedPolicy

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)

LAW_TABLE = [
    "evaluate", "--best-response", "law=cooperative", "--budget", "2048",
    "--seeds", "0", "1", "--jobs", "1", "--episodes", "6", "--seed-base", "9100000",
    "--set", "prey_action=turn_and_speed", "--set", "prey_v_max=14",
]  # fmt: skip
"""The law's table, two tiny best responses: the command the module's tests share."""


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("best_response")
    assert cli([*LAW_TABLE, "--out", str(out)]) == 0
    return out, json.loads((out / "best_response.json").read_text())


def test_each_best_response_trained_against_the_frozen_team_on_the_task(report):
    out, data = report
    for seed in (0, 1):
        run = out / "law" / "reactive" / f"ppo_prey_s{seed}"
        record = json.loads((run / "run.json").read_text())
        assert record["args"]["side"] == "prey" and record["args"]["pursuers"] == "cooperative"
        assert record["config"]["prey_action"] == "turn_and_speed"
        assert record["config"]["prey_v_max"] == 14
        assert LearnedPolicy(run).action_size == 2  # the prey controls its speed
    assert data["args"]["budget"] == 2048


def test_the_reported_rates_are_the_teams_captures_against_each_prey(report):
    out, data = report
    (row,) = data["rows"]
    cfg = HuntingConfig.from_scenario("reactive", prey_action="turn_and_speed", prey_v_max=14)
    law = CooperativeLyapunovPolicy(cfg)
    for seed, (rate, low, high) in zip((0, 1), row["best_responses"]):
        prey = LearnedPolicy(out / "law" / "reactive" / f"ppo_prey_s{seed}")
        captured = play(cfg, law, 6, seed=9100000, prey_policy=prey).success
        assert rate == pytest.approx(captured.mean()) and low <= rate <= high
    rates = [rate for rate, _, _ in row["best_responses"]]
    assert row["worst"] == min(rates) and row["mean"] == pytest.approx(np.mean(rates))
    scripted = play(cfg, law, 6, seed=9100000).success.mean()
    assert row["scripted"][0] == pytest.approx(scripted)
    table = (out / "best_response.md").read_text()
    assert table.count("| law |") == 1 and "2,048 prey steps" in table
    assert (
        json.loads((out / "law" / "reactive" / "ppo_prey_s0" / "run.json").read_text())[
            "hyperparams"
        ]["n_envs"]
        == 256
    )


def test_the_recipe_is_the_preys_without_its_mixture():
    recipe = prey_recipe(5_000, {"arena_half_width": 150.0})
    assert recipe["n_timesteps"] == 5_000 and recipe["mixture"] == {}
    assert recipe["n_envs"] * recipe["n_steps"] == 64 * 256  # the prey recipe's samples
    assert recipe["env_kwargs"]["arena_half_width"] == 150.0
    assert recipe["env_kwargs"]["terminate_on_capture"] is True  # the prey recipe's own


def test_a_team_is_needed(capsys):
    with pytest.raises(SystemExit) as exit_code:
        cli(["evaluate", "--best-response", "law"])
    assert exit_code.value.code == 2
    assert "--best-response NAME=TEAM is needed" in capsys.readouterr().err


def test_an_interrupted_table_goes_on_from_its_finished_preys(report, capsys):
    out, data = report
    model = out / "law" / "reactive" / "ppo_prey_s0" / "model.zip"
    before = model.stat().st_mtime_ns
    assert cli([*LAW_TABLE, "--out", str(out)]) == 0
    assert "reusing the finished best responses of seeds [0, 1]" in capsys.readouterr().out
    assert model.stat().st_mtime_ns == before
    again = json.loads((out / "best_response.json").read_text())
    assert again["rows"][0]["best_responses"] == data["rows"][0]["best_responses"]


def test_a_best_response_trains_against_a_team_with_memory(tmp_path):
    from hunting_env.training import SHIPPED_MEMORY_TEAM

    argv = [
        "evaluate", "--best-response", f"memory={SHIPPED_MEMORY_TEAM}", "--budget", "2048",
        "--seeds", "0", "--jobs", "1", "--episodes", "4", "--out", str(tmp_path),
    ]  # fmt: skip
    assert cli(argv) == 0
    (row,) = json.loads((tmp_path / "best_response.json").read_text())["rows"]
    assert row["team"] == "memory" and len(row["best_responses"]) == 1


def test_a_prey_learners_slots_name_their_configurations_position():
    from hunting_env.envs.vec_env import HuntingVecEnv
    from hunting_env.training import SHIPPED_MEMORY_TEAM
    from hunting_env.training.runs.resolve import team_policy

    configs = [HuntingConfig.from_scenario(s, prey_mode="agent") for s in ("straight", "reactive")]
    teams = [team_policy(str(SHIPPED_MEMORY_TEAM), c) for c in configs]
    env = HuntingVecEnv(configs, num_episodes=2, learner="prey", pursuers=teams)
    assert env.get_attr("config_index") == [0, 0, 1, 1]
    fitted = env.get_attr("config")
    assert fitted[0].obs_history == 4 and fitted[0] not in configs  # fitted to the team
