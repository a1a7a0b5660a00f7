"""The team with memory: its recipe (ppo_memory.yml) trained from the command line, and the
shipped team, which reproduces its recorded actions and was trained with the recipe as it
stands."""

import json

import numpy as np
import pytest
from recipe_pins import as_recorded

from hunting_env.cli import main as cli
from hunting_env.training.recipes.hyperparams import load_hyperparams
from hunting_env.training.runs.policy import LearnedPolicy

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)


def test_the_memory_recipe_trains_from_the_command_line(tmp_path):
    # the recipe by its name, for one rollout (its smallest whole number of agent-steps)
    argv = ["train", "--hyperparams", "ppo_memory", "--timesteps", "2000", "--eval-freq", "0"]
    assert cli([*argv, "--eval-episodes", "1", "--out", str(tmp_path), "--no-progress-bar"]) == 0
    run = tmp_path / "mixed" / "ppo_s0"
    record = json.loads((run / "run.json").read_text())
    assert record["timesteps"] == 16 * 4 * 256 * 4.5  # 16 configurations of 4 episodes, n 3-6
    assert record["config"]["sensing_delay_max"] == 3 and record["config"]["obs_history"] == 4
    assert "PAST_4_ERR_R" in record["observation_fields"]
    policy = LearnedPolicy(run)
    assert policy.observation_settings["obs_history"] == 4 and len(policy.observation_fields) == 95
    scenarios = np.load(run / "eval" / "evaluations.npz")["scenarios"]
    assert list(scenarios) == ["straight", "reactive", "reactive_noisy", "random", "delayed"]
    out = tmp_path / "eval"
    cli(["evaluate", "--policy", "cooperative", "--learned", f"memory={run}", "--suite", "sensing",
         "--episodes", "1", "--out", str(out)])  # fmt: skip
    assert "| reactive delay=3 | memory |" in (out / "results.md").read_text()


def test_the_shipped_memory_team_reproduces_its_recorded_actions():
    from hunting_env.training import SHIPPED_MEMORY_TEAM
    from hunting_env.training.population.ship import record_actions, replay

    record = np.load(SHIPPED_MEMORY_TEAM / "recorded_actions.npz")
    policy = LearnedPolicy(SHIPPED_MEMORY_TEAM)
    assert policy.record["timesteps"] >= 29_000_000 and policy.record["train_configs"] == 16
    assert record["observations"].shape == (8, 3, 95)  # the present and 4 past observations
    assert np.allclose(replay(policy, record["observations"]), record["actions"], atol=1e-5)
    again = record_actions(policy)  # the recorded observations are the seeded episode's
    assert np.allclose(again["observations"], record["observations"], atol=1e-5)


def test_the_shipped_memory_team_was_trained_with_the_recipe_as_it_stands():
    from hunting_env.training import SHIPPED_MEMORY_TEAM

    record = LearnedPolicy(SHIPPED_MEMORY_TEAM).record
    recipe = json.loads(json.dumps(load_hyperparams("ppo", "mixed", "ppo_memory"), default=str))
    # a changed ppo_memory.yml needs a newly shipped team
    assert record["hyperparams"] == as_recorded(recipe)
