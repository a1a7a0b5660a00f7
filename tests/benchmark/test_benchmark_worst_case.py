"""The leaderboard's worst-case column: the best-response protocol is part of the tiers'
content, and its column reads only best-response results played under that protocol."""

import json
from pathlib import Path

import pytest

from hunting_env.benchmark.references import SHIPPED_TEAMS
from hunting_env.benchmark.worst_case import WorstCaseError, load_worst_cases
from hunting_env.config.suites import suite_content
from hunting_env.config.tasks import TIERS, WORST_CASE

BENCHMARK = Path(__file__).resolve().parents[2] / "docs" / "benchmark"
COMMITTED = BENCHMARK / "worst_case.json"


def test_the_protocol_is_part_of_every_calibrated_tier():
    for tier in TIERS:
        assert suite_content(tier)["worst_case"] == WORST_CASE.options()
        assert "worst_case" not in suite_content(tier, 1)
    assert WORST_CASE.options()["set"] == ["prey_action=turn_and_speed", "prey_obs_version=1"]


def test_the_committed_worst_cases_are_the_best_response_measurements():
    worst = load_worst_cases(COMMITTED)
    assert worst["psro"]["best_responses"] == [0.2, 1.0, 0.08] and worst["psro"]["worst"] == 0.08
    assert worst["cooperative"]["worst"] == 0.0
    # every shipped team is measured, and the two laws
    assert set(worst) == set(SHIPPED_TEAMS) | {"cooperative", "cooperative_feedforward"}
    board = json.loads((BENCHMARK / "leaderboard.json").read_text())["suites"]
    for tier in TIERS:
        methods = board[tier]["methods"]
        assert methods["psro"]["worst_case"]["worst"] == 0.08
        assert methods["ppo_v1"]["worst_case"]["worst"] == 0.0
        assert methods["random"]["worst_case"] is None  # not measured: shown as such
    page = (BENCHMARK / "leaderboard.md").read_text()
    assert "| 8% (20%, 100%, 8%) |" in page
    # a method of several seeds shows the worst case of the one team measured, by its name
    ppo = next(line for line in page.splitlines() if line.startswith("| ppo | 5 "))
    assert ppo.endswith("| 0% (0%, 0%, 0%), ppo_v5 alone |")


def _copy(tmp_path, change_args=None, teams=None):
    source = json.loads(
        (BENCHMARK.parent / "eval/best_response_speed/best_response.json").read_text()
    )
    source["args"].update(change_args or {})
    (tmp_path / "br.json").write_text(json.dumps(source))
    mapping = {"source": "br.json", "teams": teams or {"psro": "psro_s1"}}
    (tmp_path / "worst.json").write_text(json.dumps(mapping))
    return tmp_path / "worst.json"


def test_best_responses_of_another_protocol_are_refused_by_name(tmp_path):
    assert load_worst_cases(_copy(tmp_path))["psro"]["worst"] == 0.08
    with pytest.raises(WorstCaseError, match=r"budget 3000000 \(the protocol's 10000000\)"):
        load_worst_cases(_copy(tmp_path, {"budget": 3_000_000}))
    with pytest.raises(WorstCaseError, match=r"set \['prey_action=turn_and_speed'\]"):
        load_worst_cases(_copy(tmp_path, {"set": ["prey_action=turn_and_speed"]}))
    with pytest.raises(WorstCaseError, match=r"teams \['nobody'\] are not in"):
        load_worst_cases(_copy(tmp_path, teams={"psro": "nobody"}))
    (tmp_path / "bad.json").write_text("{}")
    with pytest.raises(WorstCaseError, match="not a worst-case file"):
        load_worst_cases(tmp_path / "bad.json")
