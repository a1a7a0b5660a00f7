"""The sensing suite of the evaluation: late and lost measurements, each a scenario with its
changes, played by name from the command line."""

from hunting_env.cli import main as cli
from hunting_env.training.evaluate import SENSING_TASKS, SUITES, task_config


def test_each_sensing_task_is_its_scenario_with_its_changes():
    assert SUITES["sensing"] == tuple(SENSING_TASKS)
    cfg = task_config("reactive delay=2")
    assert cfg.prey_mode == "reactive" and cfg.sensing_delay == 2 and cfg.has_sensing
    assert task_config("six_pursuers delay=2").n_pursuers == 6
    assert task_config("delayed").sensing_dropout == 0.2
    # --set comes last, over the task's own changes
    assert task_config("reactive delay=3", {"sensing_delay": 1}).sensing_delay == 1


def test_the_sensing_suite_is_evaluated_from_the_command_line(tmp_path, capsys):
    argv = ["evaluate", "--suite", "sensing", "--policy", "cooperative", "--episodes", "4"]
    assert cli([*argv, "--out", str(tmp_path)]) == 0
    table = (tmp_path / "results.md").read_text()
    for task in SENSING_TASKS:
        assert f"| {task} | cooperative |" in table
    # the law captures the straight-running prey through a step of delay (100% in the issue)
    row = next(line for line in table.splitlines() if line.startswith("| straight delay=1 |"))
    assert row.split("|")[3].strip() not in ("0%", "")
