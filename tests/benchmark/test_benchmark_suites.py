"""The benchmark's suites as data: pinned content hashes, every task made by name through every
API and passing the checkers, and ``train --task``."""

import dataclasses
import itertools

import gymnasium as gym
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_api_test

import hunting_env
from hunting_env import HuntingConfig, hunting_v1
from hunting_env.config.scenarios import SCENARIOS
from hunting_env.config.suites import (
    get_suite,
    get_suite_tasks,
    suite_content,
    suite_hash,
    task_config,
)
from hunting_env.config.tasks import (
    CALIBRATION_SEED,
    SUITE_VERSIONS,
    SUITES,
    TASKS,
    TEST_SEED,
    TIERS,
)
from hunting_env.core.batched import MAX_NUM_ENVS
from hunting_env.training.recipes.arguments import parse_args

PINNED = {
    "easy": "26e9745e99b4c1e7",
    "medium": "e1e992e3ee46de20",
    "hard": "9657e27cb245ea52",
    "sensing": "2ccd473cf62f28f8",
    "adversary": "86d056d1edcea960",
    "world": "2313a431e4a52bd7",
    "generalisation": "07a270cdf78f504a",
}
"""The suites' content hashes. A change here comes with a new suite version (docs/benchmark):
results of two versions are never compared."""
PINNED_EARLIER = {
    ("easy", 1): "8afc1a652fc99751",
    ("medium", 1): "f6a8a20b2f865b84",
    ("hard", 1): "ac5ef3629d8e9d53",
}
"""The tiers of version 1, still playable: their contents are what they were."""


def test_suite_hashes_are_pinned():
    assert {name: suite_hash(name) for name in SUITES} == PINNED
    earlier = {
        (name, version): suite_hash(name, version)
        for name, versions in SUITE_VERSIONS.items()
        for version in versions
        if version != SUITES[name].version
    }
    assert earlier == PINNED_EARLIER


def test_the_tiers_of_version_2_are_calibrated_on_seeds_of_their_own():
    ranges = {
        "test": range(TEST_SEED, TEST_SEED + MAX_NUM_ENVS),
        "calibration": range(CALIBRATION_SEED, CALIBRATION_SEED + MAX_NUM_ENVS),
        "training, evaluation and validation": range(0, 3_000_000),
        "the issues' unseen seeds": range(9_100_000, 9_100_000 + MAX_NUM_ENVS),
    }
    for a, b in itertools.combinations(ranges.values(), 2):
        assert a.stop <= b.start or b.stop <= a.start
    for tier in TIERS:
        content = suite_content(tier)
        assert (content["version"], content["calibration_seed"]) == (2, CALIBRATION_SEED)
        assert all(task["config"]["reward_version"] == 2 for task in content["tasks"])
        assert "calibration_seed" not in suite_content(tier, 1)
        assert all(
            "reward_version" not in task["config"] for task in suite_content(tier, 1)["tasks"]
        )
    assert get_suite("sensing").calibration_seed is None


def test_an_unknown_suite_version_is_refused_by_name():
    with pytest.raises(ValueError, match=r"suite 'hard' has no version 3; allowed: 1, 2"):
        get_suite_tasks("hard", 3)
    with pytest.raises(ValueError, match=r"suite 'sensing' has no version 2; allowed: 1"):
        suite_hash("sensing", 2)


def test_any_change_to_a_task_changes_the_hash(monkeypatch):
    before = {name: suite_hash(name) for name in ("easy", "medium")}
    content = suite_content("easy")
    assert content["tasks"][2]["config"]["capture_tol_r"] == HuntingConfig().capture_tol_r
    # a default the task inherits from its scenario
    monkeypatch.setitem(SCENARIOS, "straight", {**SCENARIOS["straight"], "capture_tol_r": 2.0})
    assert suite_hash("easy") != before["easy"]
    assert suite_hash("medium") == before["medium"]
    monkeypatch.undo()
    assert suite_hash("easy") == before["easy"]
    # how the task is played
    monkeypatch.setitem(TASKS, "straight", dataclasses.replace(TASKS["straight"], episodes=99))
    assert suite_hash("easy") != before["easy"]


def test_the_tiers_and_tracks_name_known_tasks_once():
    assert TIERS == ("easy", "medium", "hard")
    for name, suite in SUITES.items():
        assert suite.tasks and len(set(suite.tasks)) == len(suite.tasks), name
        assert set(suite.tasks) <= set(TASKS)
    tier_tasks = [t for tier in TIERS for t in get_suite_tasks(tier)]
    assert len(tier_tasks) == len(set(tier_tasks)), "a task belongs to one tier at most"


def test_a_task_is_its_scenario_with_its_changes():
    cfg = task_config("arena-obstacles-prey-24")
    assert (cfg.prey_speed, cfg.arena_half_width, cfg.obstacle_count) == (24.0, 150.0, 8)
    assert cfg.capture_hold_time == 0.3
    assert dict(task_config("noisy-sensing-x7").sensing_noise)["ERR_R"] == pytest.approx(0.14)
    assert HuntingConfig.from_scenario("reactive-delay-2") == HuntingConfig.from_scenario(
        "reactive", sensing_delay=2
    )


@pytest.mark.parametrize("name", list(TASKS))
def test_every_task_passes_the_checkers(name):
    env = hunting_env.parallel_env(task=name)
    assert env.config == task_config(name)
    parallel_api_test(env, num_cycles=60)
    api_test(hunting_v1.env(task=name), num_cycles=30)
    if TASKS[name].prey:  # the prey is an agent: its own Gymnasium view, not the team's
        assert "prey_0" in env.possible_agents
        check_env(gym.make("hunting_env/HuntingPrey-v1", scenario=name).unwrapped)
    else:
        check_env(gym.make("hunting_env/HuntingCentralized-v1", scenario=name).unwrapped)


def test_a_learned_prey_task_is_played_by_its_shipped_prey():
    from hunting_env.baselines import make_policy
    from hunting_env.benchmark.play import task_scores
    from hunting_env.training import SHIPPED_DIR
    from hunting_env.training.runs.policy import LearnedPolicy
    from hunting_env.training.runs.resolve import task_prey

    learned = [name for name in get_suite_tasks("adversary") if TASKS[name].prey]
    assert learned == ["reactive-learned-prey-speed", "arena-learned-prey-20"]
    for name in learned:
        spec, cfg = TASKS[name], task_config(name)
        prey = LearnedPolicy(SHIPPED_DIR / spec.prey)
        assert prey.side == "prey" and cfg.prey_mode == "agent"
        assert prey.prey_settings == {key: getattr(cfg, key) for key in prey.prey_settings}
        assert prey.record["config"]["prey_speed"] == cfg.prey_speed
        assert task_prey(spec, cfg) is not None
    assert task_prey(TASKS["reactive"], task_config("reactive")) is None
    # the shipped team's exploit: the law, which it was not trained against, catches it at times
    scores = task_scores(learned[0], lambda cfg: make_policy("cooperative", cfg), episodes=8)
    scripted = task_scores("reactive", lambda cfg: make_policy("cooperative", cfg), episodes=8)
    assert scores["capture"] < scripted["capture"] and scores["outcomes"] != scripted["outcomes"]


def test_an_unknown_task_is_refused_by_name():
    with pytest.raises(ValueError, match="unknown task 'hardest'.*noisy-sensing-x5"):
        hunting_env.parallel_env(task="hardest")
    with pytest.raises(ValueError, match="pass no config or scenario"):
        hunting_env.parallel_env(task="reactive", scenario="straight")
    with pytest.raises(ValueError, match="unknown scenario 'hardest'"):
        HuntingConfig.from_scenario("hardest")


def test_train_takes_a_task_by_name(capsys):
    args = parse_args(["--task", "mixed-team-prey-14.5"])
    assert args.scenario == "mixed-team-prey-14.5"
    with pytest.raises(SystemExit):
        parse_args(["--task", "hardest"])
    assert "--task 'hardest'; allowed: paper-case-a" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        parse_args(["--task", "reactive", "--scenario", "straight"])
    assert "give --task or --scenario" in capsys.readouterr().err
