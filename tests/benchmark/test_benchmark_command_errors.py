"""What the benchmark command says when a policy or an option is wrong: one line, on a line of
its own, before or instead of any file."""

import sys

import pytest

import hunting_env
from hunting_env.benchmark.command import main

POLICIES = """
import numpy as np

def nan(cfg):
    return lambda obs: np.full(obs.shape[:-1] + (2,), np.nan)

def words(cfg):
    return lambda obs: np.full(obs.shape[:-1] + (2,), "fast")
"""


@pytest.fixture
def policies(tmp_path, monkeypatch):
    (tmp_path / "wrong_policies.py").write_text(POLICIES)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "wrong_policies"
    sys.modules.pop("wrong_policies", None)


@pytest.mark.parametrize(
    "callable_name, message",
    [
        ("nan", "the policy's actions contain a non-finite value"),
        ("words", "the policy's actions have dtype <U4; allowed: integer or floating numbers"),
    ],
)
def test_a_wrong_policy_is_one_error_line_not_glued_to_the_progress_bar(
    tmp_path, capsys, policies, callable_name, message
):
    argv = ["--tier", "easy", "--policy", f"{policies}:{callable_name}", "--episodes", "2"]
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    last = err.rstrip("\n").split("\r")[-1].split("\n")[-1]
    assert last.startswith("hunting-env benchmark: error: ") and message in last, err
    assert "Traceback" not in err and not (tmp_path / "out").exists()


def test_more_episodes_than_a_batch_holds_name_the_option(tmp_path, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--tier", "easy", "--policy", "cooperative", "--episodes", "1000000000"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "--episodes 1000000000: allowed 0 (each task's own) to 262,144" in err


@pytest.mark.parametrize("task", [["reactive"], 3])
def test_a_task_that_is_not_a_name_is_refused_with_the_names(task):
    with pytest.raises(ValueError, match=r"unknown task .*; allowed: paper-case-a, "):
        hunting_env.parallel_env(task=task)
