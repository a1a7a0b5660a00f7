"""The benchmark's results files, their schema, the leaderboard and the command."""

import json
import os
import re
from pathlib import Path

import numpy as np
import pytest

from hunting_env.benchmark.aggregate import method_summary
from hunting_env.benchmark.command import main as benchmark
from hunting_env.benchmark.report import build_report
from hunting_env.benchmark.results import (
    ResultsError,
    load_results,
    make_result,
    validate,
    write_result,
)
from hunting_env.config.suites import get_suite, get_suite_tasks, suite_hash
from hunting_env.config.tasks import TASKS
from hunting_env.training.evaluation.stats import wilson_interval

ROOT = Path(__file__).resolve().parents[2]


def fake_result(suite, method, rates, seed=None, version=None, seeds="test"):
    """A valid result of ``method`` capturing each task of ``suite`` (at ``version``) at the
    given rates, on its test or its calibration episodes."""
    tasks = {}
    first = get_suite(suite, version).calibration_seed if seeds == "calibration" else None
    for name, rate in zip(get_suite_tasks(suite, version), rates, strict=True):
        n = TASKS[name].episodes
        k = round(rate * n)
        low, high = wilson_interval(k, n)
        tasks[name] = {
            "episodes": n, "test_seed": first or TASKS[name].test_seed, "capture": k / n,
            "capture_low": low, "capture_high": high, "clean_capture": k / n,
            "hold": 1.0 if k else None, "capture_time": 9.0 if k else None,
            "collisions": 0.0, "outcomes": "1" * k + "0" * (n - k),
        }  # fmt: skip
    return make_result(suite, method, tasks, seed, version=version, seeds=seeds)


HARD = get_suite_tasks("hard")
FIRST = HARD[0]


def rates(suite, default, **by_index):
    """A rate for each task of ``suite``: ``default``, or ``by_index["t<k>"]`` for task k."""
    return [by_index.get(f"t{k}", default) for k in range(len(get_suite_tasks(suite)))]


def write_all(folder, results):
    names = [f"{r['suite']}_{r['method']}_{r['instance']['seed']}.json" for r in results]
    return [write_result(r, folder / name) for r, name in zip(results, names, strict=True)]


def test_a_result_carries_its_suite_and_validates():
    result = fake_result("hard", "law", rates("hard", 0.1))
    assert result["suite_hash"] == suite_hash("hard") and result["full_protocol"]
    validate(json.loads(json.dumps(result)))


@pytest.mark.parametrize(
    "damage, message",
    [
        (lambda r: r.pop("suite_hash"), "'suite_hash' is a required property"),
        (lambda r: r["tasks"][FIRST].update(capture=1.5), f"tasks/{FIRST}/capture"),
        (lambda r: r["tasks"][FIRST].update(outcomes="01"), "outcomes do not match"),
        (lambda r: r["tasks"].pop(FIRST), "are not suite 'hard'"),
        (lambda r: r.update(method="a b"), "method"),
    ],
)
def test_a_damaged_result_is_refused_by_name(damage, message):
    result = fake_result("hard", "law", rates("hard", 0.1))
    damage(result)
    with pytest.raises(ResultsError, match=message):
        validate(result, "law.json")


def test_results_of_two_suite_versions_are_never_mixed(tmp_path):
    old = fake_result("hard", "law", [0.1] * len(get_suite_tasks("hard", 1)), version=1)
    new = fake_result("hard", "ppo", rates("hard", 0.5), seed=0)
    assert (old["suite_version"], old["suite_hash"]) == (1, suite_hash("hard", 1))
    files = write_all(tmp_path, [old, new])
    with pytest.raises(ResultsError, match="different suite versions are never compared"):
        load_results(files)
    assert benchmark(["--report", *map(str, files), "--out", str(tmp_path / "board")]) == 2


def test_an_earlier_versions_hash_and_tasks_are_checked_too():
    old = fake_result("hard", "law", [0.1] * len(get_suite_tasks("hard", 1)), version=1)
    with pytest.raises(ResultsError, match="is not suite 'hard' version 1's ac5ef3629d8e9d53"):
        validate(dict(old, suite_hash=suite_hash("hard")), "old.json")
    with pytest.raises(ResultsError, match="are not suite 'hard' version 1's"):
        validate(dict(old, tasks=fake_result("hard", "law", rates("hard", 0.1))["tasks"]))


def test_calibration_results_are_checked_against_the_calibration_seed():
    calibrating = fake_result("hard", "law", rates("hard", 0.1), seeds="calibration")
    assert {t["test_seed"] for t in calibrating["tasks"].values()} == {20_000_000}
    validate(calibrating)
    on_test_seeds = fake_result("hard", "law", rates("hard", 0.1))
    with pytest.raises(ResultsError, match=r"the protocol plays 100 from seed 20000000"):
        validate(dict(on_test_seeds, seeds="calibration"), "cal.json")
    track = fake_result("sensing", "law", rates("sensing", 0.1))
    with pytest.raises(ResultsError, match="has no calibration seeds; allowed: test"):
        validate(dict(track, seeds="calibration"))


def test_the_calibration_reads_both_seed_sets_and_the_leaderboard_only_the_test_episodes(tmp_path):
    test = [fake_result("hard", m, rates("hard", 0.3)) for m in ("cooperative", "other")]
    calibrating = fake_result("hard", "cooperative", rates("hard", 0.3), seeds="calibration")
    other = fake_result("hard", "other", rates("hard", 0.3, t1=0.7), seeds="calibration")
    files = write_all(tmp_path, test) + write_all(tmp_path / "cal", [calibrating, other])
    document = build_report(files, tmp_path / "board", figures=False)
    (check,) = document["calibration"]
    assert [row["meets_rule"] for row in check["tasks"]] == [True, False, True, True, True]
    assert check["tasks"][1]["calibration"]["best_capture"] == 0.7
    assert document["suites"]["hard"]["methods"]["other"]["mean"] == pytest.approx(0.3)
    table = (tmp_path / "board" / "calibration.md").read_text()
    assert "| hard | " + HARD[1] + " | 30% / 30% | other / cooperative (+1) | 70% / 30% |" in table
    with pytest.raises(
        ValueError, match=r"the references on the calibration episodes \['cooperative'\]"
    ):
        build_report(files[:3], tmp_path / "board2", figures=False)
    with pytest.raises(ValueError, match="without their test results"):
        build_report(files[2:], tmp_path / "board3", figures=False)


def test_repeated_and_quick_check_results_are_refused(tmp_path):
    one = fake_result("hard", "ppo", rates("hard", 0.5), seed=0)
    with pytest.raises(ResultsError, match="a second result"):
        load_results(write_all(tmp_path, [one]) * 2)
    quick = dict(one, full_protocol=False)
    (tmp_path / "quick.json").write_text(json.dumps(quick))
    with pytest.raises(ResultsError, match="fewer episodes than the protocol"):
        load_results([tmp_path / "quick.json"])


def test_the_summary_is_the_iqm_with_an_interval():
    per_seed = [[1, 1, 1, 1, 0.9, 0.8, 0.5, 0.2], [1, 1, 1, 0.9, 0.9, 0.7, 0.4, 0.1],
                [1, 1, 1, 1, 1, 1, 0.6, 0.3]]  # fmt: skip
    size = len(get_suite_tasks("medium"))
    seeds = [
        fake_result("medium", "ppo", (r * size)[:size], seed=s) for s, r in enumerate(per_seed)
    ]
    row = method_summary(seeds, reps=500)
    scores = np.array([[t["capture"] for t in r["tasks"].values()] for r in seeds]).ravel()
    middle = np.sort(scores)[len(scores) // 4 : len(scores) - len(scores) // 4]
    assert row["iqm"] == pytest.approx(middle.mean())
    assert row["iqm_low"] <= row["iqm"] <= row["iqm_high"] and row["iqm_low"] < row["iqm_high"]
    single = method_summary([fake_result("medium", "law", rates("medium", 0.5))], reps=500)
    assert single["iqm"] == pytest.approx(0.5) and single["iqm_low"] < 0.5 < single["iqm_high"]


def test_the_leaderboard_ranks_compares_and_calibrates(tmp_path):
    results = [
        fake_result("hard", "cooperative", rates("hard", 0.1, t1=0.0)),
        fake_result("hard", "ppo", rates("hard", 0.4, t0=0.9, t1=0.0), seed=0),
        fake_result("hard", "ppo", rates("hard", 0.5, t0=0.8, t1=0.0), seed=1),
        fake_result("easy", "cooperative", rates("easy", 1.0, t3=0.95, t4=0.92)),
    ]
    document = build_report(write_all(tmp_path, results), tmp_path / "board", figures=True)
    board = (tmp_path / "board" / "leaderboard.md").read_text().split("## hard")[1]
    assert board.index("| ppo | 2 (0, 1)") < board.index("| cooperative | 1 (–)")
    assert document["suites"]["hard"]["improvement_over_law"]["ppo"] > 0.5
    checks = {c["suite"]: c for c in document["calibration"]}
    assert checks["easy"]["ok"] and not checks["hard"]["ok"]
    hard = {row["task"]: row for row in checks["hard"]["tasks"]}
    assert not hard[HARD[0]]["meets_rule"]  # ppo captures 85% there
    assert not hard[HARD[1]]["meets_rule"] and not hard[HARD[1]]["solvable"]  # nobody above 0%
    assert all(hard[task]["meets_rule"] for task in HARD[2:])
    for suite in ("hard", "easy"):
        assert (tmp_path / "board" / f"profile_{suite}.png").stat().st_size > 1000
    assert "**no**" in (tmp_path / "board" / "calibration.md").read_text()


def test_a_tie_in_iqm_is_ranked_by_the_mean(tmp_path):
    results = [  # the same IQM (the one task at 0 is trimmed); read in this order
        fake_result("easy", "dropped_one", rates("easy", 1.0, t0=0.0)),
        fake_result("easy", "every_one", rates("easy", 1.0)),
    ]
    document = build_report(write_all(tmp_path, results), tmp_path / "board", figures=False)
    rows = document["suites"]["easy"]["methods"]
    assert rows["dropped_one"]["iqm"] == rows["every_one"]["iqm"] == 1.0
    board = (tmp_path / "board" / "leaderboard.md").read_text()
    assert board.index("| every_one |") < board.index("| dropped_one |")


def test_the_command_lists_plays_and_writes_valid_results(tmp_path, capsys):
    assert benchmark(["--list"]) == 0
    listing = capsys.readouterr().out
    for suite in ("easy", "medium", "hard", "sensing", "adversary", "world", "generalisation"):
        assert f"{suite} (" in listing and suite_hash(suite) in listing
    out = tmp_path / "pp"
    assert benchmark(["--tier", "hard", "--policy", "pure_pursuit", "--episodes", "2",
                      "--out", str(out)]) == 0  # fmt: skip
    result = json.loads((out / "results" / "pure_pursuit.json").read_text())
    validate(result)
    assert not result["full_protocol"]
    assert [t["episodes"] for t in result["tasks"].values()] == [2] * len(HARD)
    with pytest.raises(SystemExit) as exit_status:
        benchmark(["--tier", "hard"])
    assert exit_status.value.code == 2
    assert "--policy, --learned or --references" in capsys.readouterr().err


def test_an_earlier_version_and_the_calibration_episodes_are_played_by_option(tmp_path, capsys):
    assert "hard version 1 (hash ac5ef3629d8e9d53, --suite-version 1)" in _listing(capsys)
    out = tmp_path / "v1"
    assert benchmark(["--tier", "hard", "--suite-version", "1", "--policy", "pure_pursuit",
                      "--episodes", "2", "--out", str(out)]) == 0  # fmt: skip
    result = json.loads((out / "results" / "pure_pursuit.json").read_text())
    assert (result["suite_version"], list(result["tasks"])) == (1, list(get_suite_tasks("hard", 1)))
    out = tmp_path / "cal"
    assert benchmark(["--tier", "hard", "--seeds", "calibration", "--policy", "pure_pursuit",
                      "--out", str(out), "--no-figures"]) == 0  # fmt: skip
    result = json.loads((out / "results" / "pure_pursuit.json").read_text())
    assert result["seeds"] == "calibration" and result["full_protocol"]
    assert {t["test_seed"] for t in result["tasks"].values()} == {20_000_000}
    assert "give them to --report with the test results of hard" in capsys.readouterr().out
    capsys.readouterr()
    assert benchmark(["--tier", "hard", "--suite-version", "3", "--policy", "random",
                      "--out", str(tmp_path / "x")]) == 2  # fmt: skip
    assert "suite 'hard' has no version 3; allowed: 1, 2" in capsys.readouterr().err
    assert benchmark(["--tier", "sensing", "--seeds", "calibration", "--policy", "random",
                      "--out", str(tmp_path / "y")]) == 2  # fmt: skip
    assert "has no calibration seeds" in capsys.readouterr().err
    assert not (tmp_path / "x").exists() and not (tmp_path / "y" / "results").exists()


def _listing(capsys) -> str:
    capsys.readouterr()
    assert benchmark(["--list"]) == 0
    return capsys.readouterr().out


def test_the_intervals_are_the_same_from_run_to_run():
    """rliable's bootstrap draws from NumPy's global state: the interval is seeded anyway."""
    from hunting_env.training.evaluation.stats import iqm_interval

    scores = np.random.default_rng(1).random((3, 10))
    first = iqm_interval(scores, reps=500)
    np.random.seed(123)  # whatever state the caller left
    assert iqm_interval(scores, reps=500) == first
    state = np.random.get_state()[1].copy()
    iqm_interval(scores, reps=500)
    assert (np.random.get_state()[1] == state).all()  # and the caller's state is left alone


def test_no_results_file_is_refused_and_writes_nothing(tmp_path):
    with pytest.raises(ValueError, match="no results files to rank"):
        build_report([], tmp_path / "board")
    assert not (tmp_path / "board").exists()


def _set(key, value):
    return lambda r: r["tasks"][FIRST].update({key: value})


@pytest.mark.parametrize(
    "damage, message",
    [
        (_set("capture_time", float("nan")), f"tasks/{FIRST}/capture_time: nan is not a finite"),
        (_set("collisions", float("inf")), f"tasks/{FIRST}/collisions: inf is not a finite"),
        (lambda r: r["tasks"][FIRST].update(outcomes="0" * 99 + "\n"), "allowed: only 0 and 1"),
        (_set("capture", 0.5), "capture 0.5 is not its outcomes' mean 0.1"),
        (_set("capture_low", 0.2), "capture_low 0.2 <= capture 0.1 <= capture_high"),
        (lambda r: r.update(suite_hash="0123456789abcdef"), "suite_hash 0123456789abcdef is not"),
        (_set("test_seed", 5), "full_protocol with 100 episodes from seed 5; the protocol"),
    ],
)
def test_a_result_that_cannot_be_true_is_refused_by_name(damage, message):
    result = fake_result("hard", "law", rates("hard", 0.1))
    damage(result)
    with pytest.raises(ResultsError, match=re.escape(message)):
        validate(result, "law.json")


def test_full_protocol_with_fewer_episodes_is_refused():
    result = fake_result("hard", "law", rates("hard", 0.1))
    task = result["tasks"][FIRST]
    task.update(episodes=5, outcomes="00000", capture=0.0, capture_low=0.0, clean_capture=0.0)
    with pytest.raises(ResultsError, match="full_protocol with 5 episodes"):
        validate(result, "law.json")


def test_results_of_one_unverifiable_suite_version_with_two_task_sets_are_refused(tmp_path):
    one = fake_result("hard", "a", rates("hard", 0.1))
    two = fake_result("hard", "b", rates("hard", 0.2))
    for result in (one, two):  # a suite version this package does not have
        result.update(suite_version=9, suite_hash="0123456789abcdef")
    two["tasks"].pop(FIRST)
    files = write_all(tmp_path, [one, two])
    with pytest.raises(ResultsError, match="results of different task sets are never compared"):
        load_results(files)
    assert benchmark(["--report", *map(str, files), "--out", str(tmp_path / "board")]) == 2


OUTSIDE_POLICY = """
from hunting_env.baselines import CooperativeLyapunovPolicy


def make_policy(cfg):
    return CooperativeLyapunovPolicy(cfg)
"""


@pytest.mark.slow
def test_an_outside_policy_by_name_is_ranked_beside_the_committed_results(tmp_path):
    import subprocess
    import sys

    (tmp_path / "mypolicies.py").write_text(OUTSIDE_POLICY)
    script = Path(sys.executable).with_name("hunting-env")  # the console script, as a user runs it
    command = [str(script)] if script.exists() else [sys.executable, "-m", "hunting_env.cli"]
    played = subprocess.run(
        [*command, "benchmark", "--tier", "easy", "--policy", "mine=mypolicies:make_policy"]
        + ["--out", "out", "--no-figures"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},
    )
    assert played.returncode == 0, played.stderr[-2000:]
    mine = json.loads((tmp_path / "out" / "results" / "mine.json").read_text())
    assert mine["method"] == "mine" and mine["full_protocol"]
    committed = sorted((ROOT / "docs" / "benchmark" / "results" / "easy").glob("*.json"))
    law = json.loads(
        (ROOT / "docs" / "benchmark" / "results" / "easy" / "cooperative.json").read_text()
    )
    assert {t: s["outcomes"] for t, s in mine["tasks"].items()} == {
        t: s["outcomes"] for t, s in law["tasks"].items()
    }  # the law, played as an outside policy, gives the law's episodes
    board = build_report(
        [*committed, tmp_path / "out" / "results" / "mine.json"], tmp_path / "board", figures=False
    )
    assert "| mine |" in (tmp_path / "board" / "leaderboard.md").read_text() and board


def test_the_headline_is_the_mean_and_shows_the_failed_tasks(tmp_path):
    easy = get_suite_tasks("easy")
    # the IQM over (seed, task) trims exactly the two failed tasks of every seed
    seeds = [
        fake_result("easy", "fails_two", rates("easy", 1.0, t3=0.0, t5=0.0), seed=s)
        for s in range(5)
    ]
    row = method_summary(seeds, reps=500)
    assert row["iqm"] == 1.0 and row["mean"] == pytest.approx(6 / 8)
    assert row["mean_low"] <= row["mean"] <= row["mean_high"] <= 1.0
    assert row["tasks_solved"] == 6 and row["tasks"] == 8
    assert row["worst_task"] in (easy[3], easy[5]) and row["worst_capture"] == 0.0
    steady = fake_result("easy", "steady", rates("easy", 0.92))
    files = write_all(tmp_path, [*seeds, steady])
    build_report(files, tmp_path / "board", figures=False)
    board = (tmp_path / "board" / "leaderboard.md").read_text()
    assert "capture, mean [95% CI] | tasks solved (≥ 90%) | worst task | IQM [95% CI]" in board
    assert board.index("| steady |") < board.index("| fails_two |")  # 92% beats 75%
    assert f"| 6 of 8 | {easy[3]} 0% | 100% [100%, 100%] |" in board


def test_the_headlines_interval_resamples_episodes_for_one_instance_and_seeds_for_several():
    one = method_summary([fake_result("medium", "law", rates("medium", 0.5))], reps=500)
    assert one["mean_low"] < 0.5 < one["mean_high"]  # the episodes' uncertainty
    alike = [fake_result("medium", "m", rates("medium", 0.5), seed=s) for s in range(3)]
    apart = [
        fake_result("medium", "m", rates("medium", r), seed=s)
        for s, r in enumerate([0.1, 0.5, 0.9])
    ]
    narrow, wide = method_summary(alike, reps=500), method_summary(apart, reps=500)
    assert narrow["mean"] == pytest.approx(wide["mean"])
    assert wide["mean_high"] - wide["mean_low"] > 2 * (narrow["mean_high"] - narrow["mean_low"])
