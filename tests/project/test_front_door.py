"""What a newcomer reads first holds together: the README and the installation page give the
same set-up and the same times, say what the tests cost and where the CPU build of PyTorch
comes from, and the README's results use no name it does not explain."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
INSTALL = (ROOT / "docs" / "install.md").read_text()
GLOSSARY = (ROOT / "docs" / "glossary.md").read_text()


def bash_blocks(text: str) -> list[str]:
    return re.findall(r"```bash\n(.*?)```", text, flags=re.S)


def test_the_readme_and_the_install_page_give_one_set_up_and_one_time():
    assert bash_blocks(README)[:2] == bash_blocks(INSTALL)[:2]
    reproduce = r"metrics table to `runs/paper/` \(about\s+([^)]*)\)"
    assert re.search(reproduce, README).group(1) == re.search(reproduce, INSTALL).group(1)


def test_the_readme_says_what_the_tests_cost_and_where_the_cpu_build_comes_from():
    assert re.search(r"about \d+ minutes on a 2-core machine", README)
    assert re.search(r"\d(\.\d)? GB of disk", README)
    assert "https://download.pytorch.org/whl/cpu" in README


def test_the_readme_uses_no_internal_name_and_links_the_glossary():
    assert "(docs/glossary.md)" in README
    assert not re.findall(r"\bSHIPPED_[A-Z_]+", README)
    for term in ("hold", "clean capture", "best response", "PSRO", "agent-step", "IQM"):
        assert f"**{term}" in GLOSSARY, term


def test_the_readme_benchmark_table_is_the_leaderboards_headline():
    import json

    board = json.loads((ROOT / "docs" / "benchmark" / "leaderboard.json").read_text())
    law = board["suites"]
    row = next(line for line in README.splitlines() if line.startswith("| cooperative law"))
    for suite, cell in zip(("easy", "medium", "hard"), row.split(" | ")[2:], strict=True):
        summary = law[suite]["methods"]["cooperative"]
        assert cell.startswith(f"{summary['mean']:.0%} [{summary['mean_low'] * 100:.0f}, ")
        assert f"{summary['tasks_solved']}/{summary['tasks']} solved" in cell
    assert "worst straight-delay-3 0%" in README  # PPO v5's failed easy task shows
