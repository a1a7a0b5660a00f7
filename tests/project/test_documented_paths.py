"""Every import path that the README, the docs and CHANGELOG show resolves: the paths of today
directly, those that 0.4 moved through ``hunting_env.moved`` to the same object, with a
``DeprecationWarning`` that names the new path; ``python -m`` of an old path runs its command."""

import importlib
import importlib.util
import re
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

from hunting_env import moved

ROOT = Path(__file__).resolve().parents[2]
PAGES = [
    ROOT / "README.md",
    ROOT / "hunting_env" / "training" / "README.md",
    *sorted((ROOT / "docs").rglob("*.md")),
]
CHANGELOG = ROOT / "CHANGELOG.md"
MOVED_IN_04 = ("hunting_env.training.", "hunting_env.benchmarks", "hunting_env.leaderboard")
"""CHANGELOG's history names the paths of every release; those that 0.4 moved must still work
(the older moves' tables name paths of 0.2, which 0.3 dropped)."""
DOTTED = re.compile(r"\bhunting_env(?:\.[A-Za-z_][A-Za-z0-9_]*)+")
FROM_IMPORT = re.compile(r"\bfrom (hunting_env[\w.]*) import ([\w, ]+)")


def documented_paths() -> list[str]:
    found = set()
    for page in [*PAGES, CHANGELOG]:
        text = page.read_text()
        paths = set(DOTTED.findall(text))
        for module, names in FROM_IMPORT.findall(text):
            paths.update(f"{module}.{name.strip()}" for name in names.split(",") if name.strip())
        if page == CHANGELOG:
            paths = {p for p in paths if p.startswith(MOVED_IN_04)}
        found.update(p for p in paths if not p.endswith("_"))  # "SHIPPED_*" names a family
    return sorted(found)


def resolve(path: str):
    """The object a dotted path names: its longest importable module, then attributes."""
    parts = path.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            target = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError as exc:
            if exc.name is None or not ".".join(parts[:cut]).startswith(exc.name):
                raise
            continue
        for name in parts[cut:]:
            target = getattr(target, name)
        return target
    raise ModuleNotFoundError(path)


PATHS = documented_paths()
OPTIONAL = ("backends.rllib", "backends.benchmarl", "rllib_", "benchmarl_task", "benchmarl_exp")
"""Modules that need a library of another virtual environment (ray, BenchMARL): resolved in
their own environments' suites (tests_rllib, tests_benchmarl)."""


def test_the_pages_show_import_paths():
    assert len(PATHS) > 60
    assert "hunting_env.training.runs.policy" in PATHS


@pytest.mark.parametrize("path", [p for p in PATHS if not any(o in p for o in OPTIONAL)])
def test_a_documented_path_resolves(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # the moved paths: tested below
        resolve(path)


@pytest.mark.parametrize("old", sorted(set(moved.MOVED) - {"hunting_env.benchmarks"}))
def test_a_moved_path_is_the_new_module_with_a_warning(old):
    if any(o in old for o in OPTIONAL):  # needs ray or BenchMARL to run: found, not imported
        assert importlib.util.find_spec(moved.MOVED[old]).origin.endswith(".py")
        return
    sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning, match=re.escape(moved.MOVED[old])):
        module = importlib.import_module(old)
    assert module is importlib.import_module(moved.MOVED[old])
    assert module.__spec__.name == moved.MOVED[old]


def test_a_moved_package_brings_its_submodules():
    sys.modules.pop("hunting_env.benchmarks.throughput", None)
    with pytest.warns(DeprecationWarning, match="hunting_env.speed.throughput"):
        throughput = importlib.import_module("hunting_env.benchmarks.throughput")
    assert throughput is importlib.import_module("hunting_env.speed.throughput")
    assert moved.new_name("hunting_env.leaderboard.results") == "hunting_env.benchmark.results"
    assert moved.new_name("hunting_env.training.train") is None


def test_the_path_in_the_shipped_runs_pickles_loads_silently():
    # SB3 pickled the recipes' LinearSchedule by its 0.3 module in every shipped model.zip
    import pickle
    import zipfile

    from hunting_env.training import SHIPPED_POLICY

    data = zipfile.ZipFile(SHIPPED_POLICY / "model.zip").read("data").decode()
    assert "hunting_env.training.hyperparams.LinearSchedule" in data
    sys.modules.pop("hunting_env.training.hyperparams", None)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        schedule_class = pickle.loads(
            pickle.dumps(importlib.import_module("hunting_env.training.hyperparams").LinearSchedule)
        )
    from hunting_env.training.recipes.hyperparams import LinearSchedule

    assert schedule_class is LinearSchedule


def test_python_m_of_a_moved_command_runs_it():
    result = subprocess.run(
        [sys.executable, "-m", "hunting_env.training.crossplay", "--help"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert result.returncode == 0, result.stderr
    assert "--pursuers" in result.stdout or "usage" in result.stdout
