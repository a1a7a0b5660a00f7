"""The committed reference results: the tiers meet their calibration rules, the documents are
built from those files, and the scripted references replay them episode for episode."""

from pathlib import Path

import pytest

from hunting_env.baselines import make_policy
from hunting_env.benchmark.aggregate import calibration, group
from hunting_env.benchmark.play import task_scores
from hunting_env.benchmark.report import calibration_table
from hunting_env.benchmark.results import load_results
from hunting_env.config.suites import get_suite_tasks, suite_hash
from hunting_env.config.tasks import SUITES, TIERS

BENCHMARK = Path(__file__).resolve().parents[2] / "docs" / "benchmark"
RESULTS = load_results(sorted(BENCHMARK.glob("results/*/*.json")))
BY_SUITE = group(RESULTS)
REPLAYED_EPISODES = 8


def test_every_tier_has_committed_results_of_the_current_version():
    for tier in TIERS:
        assert tier in BY_SUITE, tier
        for runs in BY_SUITE[tier].values():
            assert {r["suite_hash"] for r in runs} == {suite_hash(tier)}


@pytest.mark.parametrize("tier", TIERS)
def test_each_tier_meets_its_rule(tier):
    check = calibration(tier, BY_SUITE[tier])
    failing = [row for row in check["tasks"] if not row["meets_rule"]]
    assert not failing, failing


def test_the_calibration_table_is_built_from_the_committed_results():
    checks = [calibration(tier, BY_SUITE[tier]) for tier in TIERS]
    committed = (BENCHMARK / "calibration.md").read_text()
    assert calibration_table(checks) in committed


def test_the_documented_tiers_are_the_suites():
    page = (BENCHMARK / "README.md").read_text()
    for name, suite in SUITES.items():
        row = next(line for line in page.splitlines() if line.startswith(f"| {name} |"))
        assert row.count("`") // 2 == len(suite.tasks), name
        for task in suite.tasks:
            assert f"`{task}`" in row, (name, task)


@pytest.mark.parametrize("policy", ["cooperative", "safe_cooperative"])
@pytest.mark.parametrize("tier", TIERS)
def test_the_scripted_references_replay_their_results(tier, policy):
    """The first episodes of each task, played again, are the committed ones exactly."""
    (committed,) = BY_SUITE[tier][policy]
    for task in get_suite_tasks(tier):
        scores = task_scores(task, lambda cfg: make_policy(policy, cfg), REPLAYED_EPISODES)
        count = scores["episodes"]
        assert scores["outcomes"] == committed["tasks"][task]["outcomes"][:count], task
