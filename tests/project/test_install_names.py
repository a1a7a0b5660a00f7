"""The distribution installs one import name, ``hunting_env``: its baselines, training and
benchmarks are ``hunting_env.baselines`` and so on, so that neither another distribution's
``training`` nor a user's own ``training/`` folder can shadow them."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_every_installed_package_is_under_hunting_env():
    from setuptools import find_packages

    text = (ROOT / "pyproject.toml").read_text()
    include = re.search(r"^include = \[(.*)\]$", text, re.M).group(1)
    packages = find_packages(str(ROOT), include=re.findall(r'"([\w.*]+)"', include))
    assert {p.split(".")[0] for p in packages} == {"hunting_env"}
    assert {"hunting_env.baselines", "hunting_env.training", "hunting_env.speed"} <= set(packages)
    # a plain package: the folders are the subpackages, none mounted from elsewhere
    assert "package-dir" not in text
    for package in packages:
        assert (ROOT / package.replace(".", "/") / "__init__.py").is_file(), package


@pytest.mark.parametrize(
    "args",
    [
        ["train", "--help"],
        ["reproduce", "--help"],
        ["speed", "--help"],
        ["benchmark", "--list"],
        ["evaluate", "--policy", "cooperative", "--scenario", "straight", "--episodes", "1"],
    ],
)
def test_a_users_own_folders_of_the_same_names_do_not_shadow_ours(tmp_path, args):
    for name in ("baselines", "training", "benchmarks", "speed", "benchmark", "leaderboard"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "__init__.py").write_text(f"raise ImportError('the user\\'s {name}')\n")
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "hunting_env.cli",
            *args,
            *(["--out", "eval"] if "evaluate" in args else []),
        ],
        cwd=tmp_path,  # python -m puts the current folder first on sys.path
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    assert "the user's" not in result.stderr
