"""The layout of docs/architecture.md holds: the import contracts of pyproject.toml
(``[tool.importlinter]``: layers that point down only, faces and backends independent of one
another, a core install without the extras), no import cycle between files (imports inside
functions included), and files and functions small enough to read."""

import ast
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import grimp
import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "hunting_env"
PYPROJECT = ROOT / "pyproject.toml"
MAX_FILE_LINES = 400
MAX_FUNCTION_LINES = 80


def import_cycles(imports: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module of the graph ``imports``
    (module -> the modules it imports): every import cycle, each as the modules in it."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []

    def visit(module: str) -> None:  # Tarjan's algorithm; the graph has ~150 modules
        index[module] = low[module] = len(index)
        stack.append(module)
        on_stack.add(module)
        for other in sorted(imports.get(module, ())):
            if other not in index:
                visit(other)
                low[module] = min(low[module], low[other])
            elif other in on_stack:
                low[module] = min(low[module], index[other])
        if low[module] == index[module]:
            component = []
            while True:
                other = stack.pop()
                on_stack.discard(other)
                component.append(other)
                if other == module:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for module in sorted(imports):
        if module not in index:
            visit(module)
    return cycles


def test_the_cycle_finder_finds_a_cycle_and_nothing_else():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert import_cycles(graph) == [["a", "b", "c"]]
    assert import_cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle_between_files():
    # grimp reads every import statement, those inside functions too; an import only under
    # `if TYPE_CHECKING:` names a type for annotations and runs nothing
    graph = grimp.build_graph("hunting_env", exclude_type_checking_imports=True, cache_dir=None)
    imports = {m: graph.find_modules_directly_imported_by(m) for m in graph.modules}
    assert import_cycles(imports) == []


def lint_imports(root: Path) -> subprocess.CompletedProcess:
    """``lint-imports`` on the tree at ``root`` (its pyproject.toml, its package first on the
    path); it exits 1 on a broken contract."""
    command = Path(sys.executable).parent / "lint-imports"
    return subprocess.run(
        [str(command), "--no-cache"],
        cwd=root,
        capture_output=True,
        text=True,
        env={**os.environ, "NO_COLOR": "1", "PYTHONPATH": str(root)},
    )


def contract_names() -> list[str]:
    """The names of pyproject.toml's import contracts, in order."""
    text = PYPROJECT.read_text()
    return re.findall(r'^\[\[tool\.importlinter\.contracts\]\]\nname = "(.*)"$', text, re.M)


def test_the_import_contracts_hold():
    # lint-imports reads [tool.importlinter] of pyproject.toml
    result = lint_imports(ROOT)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]
    kept = [line for line in result.stdout.splitlines() if " KEPT" in line]
    assert len(kept) == len(contract_names()) >= 7, result.stdout


PLANTED = [
    # (a module, an import planted in it, the contract it breaks)
    (
        "training/backends/torchrl/files.py",
        "hunting_env.training.backends.sb3.algorithms",
        "The training backends are independent of one another",
    ),
    (
        "training/evaluation/stats.py",
        "hunting_env.training.backends.torchrl.networks",
        "Evaluation and populations reach a backend only through the run loader",
    ),
    (
        "training/population/ship.py",
        "hunting_env.training.backends.sb3.algorithms",
        "Evaluation and populations reach a backend only through the run loader",
    ),
    (
        "training/runs/record.py",
        "hunting_env.training.evaluation.stats",
        "A run's files and the recipes sit below the rooms and commands that use them",
    ),
    (
        "training/backends/sb3/algorithms.py",
        "hunting_env.training.population.ship",
        "The backends sit below evaluation, populations and the commands",
    ),
    ("envs/palette.py", "hunting_env.training.runs.atomic", "Layers point down only"),
]


@pytest.mark.parametrize(("module", "planted", "contract"), PLANTED, ids=lambda x: str(x)[:40])
def test_a_planted_import_breaks_its_contract(tmp_path, module, planted, contract):
    tree = tmp_path / "tree"
    shutil.copytree(
        PACKAGE, tree / "hunting_env", ignore=shutil.ignore_patterns("shipped", "__pycache__")
    )
    shutil.copy(PYPROJECT, tree / "pyproject.toml")
    with open(tree / "hunting_env" / module, "a") as handle:
        handle.write(f"\n\ndef planted():\n    import {planted}  # noqa\n")
    result = lint_imports(tree)
    assert result.returncode == 1, result.stdout[-2000:]
    broken = [line.split(" BROKEN")[0] for line in result.stdout.splitlines() if " BROKEN" in line]
    assert contract in broken, result.stdout[-2000:]


def test_the_training_floor_has_rooms_not_a_flat_list():
    # docs/architecture.md, "The training floor": no folder of more than about 15 modules, and no
    # module name that repeats its folder's (a prefix is a folder waiting to be made)
    training = PACKAGE / "training"
    folders = [training, *(p for p in training.rglob("*") if (p / "__init__.py").is_file())]
    for folder in folders:
        modules = [p.stem for p in folder.glob("*.py") if p.name != "__init__.py"]
        assert len(modules) <= 15, (folder, modules)
        assert not [m for m in modules if m.startswith(folder.name)], (folder, modules)
    assert len(folders) >= 9


def _python_files():
    return sorted(PACKAGE.rglob("*.py"))


@pytest.mark.parametrize("path", _python_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_files_and_functions_are_small(path):
    text = path.read_text()
    assert text.count("\n") <= MAX_FILE_LINES, f"{path.name} has {text.count(chr(10))} lines"
    long = [
        f"{node.name} ({node.end_lineno - node.lineno + 1} lines)"
        for node in ast.walk(ast.parse(text))
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
        and node.end_lineno - node.lineno + 1 > MAX_FUNCTION_LINES
    ]
    assert not long, f"{path.name}: functions over {MAX_FUNCTION_LINES} lines: {long}"


def test_the_source_tree_is_the_import_tree():
    # one plain package: every folder of hunting_env/ is a subpackage, nothing is mounted
    folders = [p for p in PACKAGE.rglob("*") if p.is_dir() and any(p.glob("*.py"))]
    assert all((folder / "__init__.py").exists() for folder in folders), folders
    assert "package-dir" not in (ROOT / "pyproject.toml").read_text()
    assert not any(
        (ROOT / name).exists() for name in ("baselines", "training", "speed", "benchmark")
    )
