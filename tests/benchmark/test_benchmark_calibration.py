"""The committed reference results: the tiers meet their calibration rules on the calibration and
the test episodes against every shipped reference, the documents are built from those files, and
the scripted references replay them episode for episode; version 1 stays as it was."""

from pathlib import Path

import pytest

from hunting_env.baselines import make_policy
from hunting_env.benchmark.aggregate import HARD_BEST, calibration, group
from hunting_env.benchmark.play import task_scores
from hunting_env.benchmark.references import SHIPPED_TEAMS, reference_names
from hunting_env.benchmark.report import calibration_table
from hunting_env.benchmark.results import load_results
from hunting_env.config.suites import get_suite, get_suite_tasks, suite_hash
from hunting_env.config.tasks import SUITES, TIERS
from hunting_env.training.runs.record import read_record

BENCHMARK = Path(__file__).resolve().parents[2] / "docs" / "benchmark"
RESULTS = load_results(sorted(BENCHMARK.glob("results/*/*.json")))
BY_SUITE = group(RESULTS)
CALIBRATING = group(load_results(sorted(BENCHMARK.glob("results/*/calibration/*.json"))))
V1 = group(load_results(sorted(BENCHMARK.glob("v1/results/*/*.json"))))
REPLAYED_EPISODES = 8


def test_every_tier_has_committed_results_of_the_current_version():
    for tier in TIERS:
        assert tier in BY_SUITE, tier
        for runs in BY_SUITE[tier].values():
            assert {r["suite_hash"] for r in runs} == {suite_hash(tier)}


@pytest.mark.parametrize("tier", TIERS)
def test_each_tier_meets_its_rule_on_the_calibration_and_the_test_episodes(tier):
    check = calibration(tier, BY_SUITE[tier], CALIBRATING[tier])
    failing = [row for row in check["tasks"] if not row["meets_rule"]]
    assert not failing, failing
    assert all("calibration" in row for row in check["tasks"])


@pytest.mark.parametrize("tier", TIERS)
def test_every_shipped_reference_is_counted_on_both_seed_sets(tier):
    for table in (BY_SUITE, CALIBRATING):
        assert reference_names() <= set(table[tier]), reference_names() - set(table[tier])
    assert {
        r["test_seed"] for rs in CALIBRATING[tier].values() for r in rs[0]["tasks"].values()
    } == {get_suite(tier).calibration_seed}


def test_no_hard_task_reaches_60_percent_for_any_reference_and_each_is_solvable():
    for table in (BY_SUITE, CALIBRATING):
        for task in get_suite_tasks("hard"):
            captures = [r["tasks"][task] for rs in table["hard"].values() for r in rs]
            assert max(c["capture"] for c in captures) < HARD_BEST, task
            assert max(c["capture_low"] for c in captures) > 0, task


def test_version_1_of_the_hard_tier_fails_its_rule_once_every_reference_counts():
    """Why version 2: counted, the feed-forward law lifts three of version 1's four hard
    tasks to 68-92% (its episodes are played here on version 1's test seeds)."""
    feedforward = {
        task: task_scores(task, lambda cfg: make_policy("cooperative_feedforward", cfg))
        for task in get_suite_tasks("hard", 1)
    }
    methods = {**V1["hard"], "cooperative_feedforward": [{"tasks": feedforward}]}
    assert calibration("hard", V1["hard"])["ok"]
    failing = [r["task"] for r in calibration("hard", methods)["tasks"] if not r["meets_rule"]]
    assert failing == ["mixed-team-prey-14.5", "arena-prey-20", "arena-obstacles-prey-20"]


def test_the_calibration_table_is_built_from_the_committed_results():
    checks = [calibration(tier, BY_SUITE[tier], CALIBRATING[tier]) for tier in TIERS]
    committed = (BENCHMARK / "calibration.md").read_text()
    assert calibration_table(checks) in committed
    earlier = (BENCHMARK / "v1" / "calibration.md").read_text()
    assert calibration_table([calibration(tier, V1[tier]) for tier in TIERS]) in earlier


def test_the_documented_tiers_are_the_suites():
    page = (BENCHMARK / "README.md").read_text()
    for name, suite in SUITES.items():
        row = next(line for line in page.splitlines() if line.startswith(f"| {name} |"))
        assert row.count("`") // 2 == len(suite.tasks), name
        for task in suite.tasks:
            assert f"`{task}`" in row, (name, task)


@pytest.mark.parametrize("policy", ["cooperative", "cooperative_feedforward"])
@pytest.mark.parametrize("tier", TIERS)
def test_the_scripted_references_replay_their_results(tier, policy):
    """The first episodes of each task, played again from the test and from the calibration
    seeds, are the committed ones exactly; and version 1's test episodes too."""
    seeds = {
        "test": (BY_SUITE, None),
        "calibration": (CALIBRATING, get_suite(tier).calibration_seed),
    }
    for table, first in seeds.values():
        (committed,) = table[tier][policy]
        for task in get_suite_tasks(tier):
            make = lambda cfg: make_policy(policy, cfg)  # noqa: E731
            scores = task_scores(task, make, REPLAYED_EPISODES, first)
            count = scores["episodes"]
            assert scores["outcomes"] == committed["tasks"][task]["outcomes"][:count], task
    if policy in V1[tier]:
        (committed,) = V1[tier][policy]
        for task in get_suite_tasks(tier, 1):
            scores = task_scores(task, lambda cfg: make_policy(policy, cfg), REPLAYED_EPISODES)
            assert scores["outcomes"] == committed["tasks"][task]["outcomes"][:8], task


RETRAINED = {
    "ppo": ("v5", ["ppo_s0", "ppo_s1", "ppo_s2", "ppo_s4"]),
    "mappo": ("marl", ["mappo_s0", "mappo_s1", "mappo_s2"]),
    "ippo": ("marl", ["ippo_s0", "ippo_s1", "ippo_s2"]),
    "ippo_gru": ("marl", ["ippo_gru_s0", "ippo_gru_s1", "ippo_gru_s2"]),
    "ppo_memory": ("v5", ["ppo_memory_s0", "ppo_memory_s2"]),
}


def _seed(run_name: str) -> int:
    """The training seed a run folder's name ends with (``<method>_s<seed>``)."""
    return int(run_name.rsplit("_s", 1)[1])


@pytest.mark.parametrize("tier", TIERS)
def test_every_retrained_run_is_counted_on_both_seed_sets(tier):
    """Version 1's learned methods count in version 2's calibration with every seed of theirs
    (the shipped seed beside the runs trained again), none left out."""
    for method, (_, names) in RETRAINED.items():
        seeds = {_seed(name) for name in names}
        if method in SHIPPED_TEAMS:  # its shipped member, played by --references
            seeds.add(read_record(Path(SHIPPED_TEAMS[method]) / "run.json").seed)
        for table in (BY_SUITE, CALIBRATING):
            assert {r["instance"]["seed"] for r in table[tier][method]} == seeds, method


@pytest.mark.parametrize("method", sorted(RETRAINED))
def test_the_retrained_learned_methods_play_version_1s_results(method):
    """Version 1's learned runs, trained again with the commands that made them (their
    folders were not kept), are those runs: the first episodes of each of version 1's easy
    tasks are its committed ones exactly."""
    from hunting_env.training.runs.policy import load_run

    folder, names = RETRAINED[method]
    runs = sorted((BENCHMARK.parent / "eval" / folder / "runs").glob(f"{method}_s*"))
    assert [run.name for run in runs] == names
    committed = {r["instance"]["seed"]: r["tasks"] for r in V1["easy"][method]}
    for run in runs:
        policy, seed = load_run(run), _seed(run.name)
        for task in get_suite_tasks("easy", 1):
            scores = task_scores(task, lambda cfg, p=policy: p, REPLAYED_EPISODES)
            expected = committed[seed][task]["outcomes"][: scores["episodes"]]
            assert scores["outcomes"] == expected, (run.name, task)
