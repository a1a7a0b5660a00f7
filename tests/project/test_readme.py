"""Every Python example in the README and the documentation runs as printed, and prints what
it says it prints; every command session they show prints what they show; the documentation
site builds with warnings as errors."""

import contextlib
import io
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
PAGES = [README, *sorted((ROOT / "docs").rglob("*.md"))]
BLOCKS = [
    (page.relative_to(ROOT), k, code)
    for page in PAGES
    for k, code in enumerate(re.findall(r"```python\n(.*?)```", page.read_text(), flags=re.S))
    if not code.startswith("--8<--")  # a file included whole: its own test runs it
]


def test_the_readme_has_python_examples():
    assert [code for page, _, code in BLOCKS if page.name == "README.md"]
    assert len(BLOCKS) >= 6


def test_the_readme_is_a_front_door():
    lines = README.read_text().splitlines()
    assert len(lines) < 250, "the README stays short; the rest goes into docs/"
    for page in ("install", "cli", "environments/hunting", "model", "training", "api"):
        assert f"(docs/{page}.md)" in README.read_text(), page


@pytest.mark.parametrize(("page", "index", "code"), BLOCKS, ids=lambda x: str(x)[:40])
def test_readme_example_runs(page, index, code):
    output = io.StringIO()
    with contextlib.redirect_stdout(output):
        exec(compile(code, f"{page} example {index}", "exec"), {"__name__": "readme"})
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


SESSIONS = [
    session
    for page in PAGES
    for session in re.findall(r"```\n\$ (hunting-env [^\n]*)\n(.*?)```", page.read_text(), re.S)
]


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


@pytest.mark.slow
def test_the_documentation_site_builds_with_warnings_as_errors(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
    )
    assert result.returncode == 0, result.stderr[-3000:]
    built = (tmp_path / "environments" / "hunting" / "index.html").read_text()
    assert "HuntingConfig" in built and (tmp_path / "api" / "index.html").is_file()
    assert "BatchedHunting" in (tmp_path / "api" / "index.html").read_text()
