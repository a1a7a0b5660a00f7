"""Every Python example in the README runs as printed, and prints what it says it prints."""

import contextlib
import io
import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_the_readme_has_python_examples():
    assert len(BLOCKS) >= 3


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_example_runs(index):
    code = BLOCKS[index]
    output = io.StringIO()
    with contextlib.redirect_stdout(output):
        exec(compile(code, f"README.md example {index}", "exec"), {"__name__": "readme"})
    # a trailing "# text" on a print line is the output the README promises
    promised = [
        comment.strip()
        for line, comment in re.findall(r"^(print\(.*\))\s*#\s*(.+)$", code, flags=re.M)
    ]
    printed = output.getvalue().strip().splitlines()
    for expected in promised:
        if expected.startswith(("or ", "e.g.")):
            continue
        assert expected in printed, (expected, printed)


SESSIONS = re.findall(r"```\n\$ (hunting-env [^\n]*)\n(.*?)```", README.read_text(), flags=re.S)


def test_the_readme_shows_a_command_session():
    assert SESSIONS


@pytest.mark.parametrize(("command", "shown"), SESSIONS)
def test_a_command_prints_what_the_readme_shows(capsys, command, shown):
    from hunting_env.cli import main

    try:
        main(command.split()[1:])
    except SystemExit:
        pass
    captured = capsys.readouterr()
    assert (captured.out + captured.err).strip() == shown.strip()
