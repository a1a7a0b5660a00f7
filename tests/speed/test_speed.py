"""The throughput benchmark runs through its command line at tiny sizes and writes its table."""

import json
import subprocess
import sys

import pytest

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)


def test_quick_benchmark_writes_its_tables(tmp_path):
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "hunting_env.speed.throughput",
            "--quick",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "| batched core, n=4" in result.stdout
    # progress as each row is measured, and the quick run says its ratios are noise
    assert "bench: batched core numpy B=16:" in result.stderr and "bench: done" in result.stderr
    assert "ratios, are noise" in result.stdout
    data = json.loads((tmp_path / "bench.json").read_text())
    assert [(row["backend"], row["B"]) for row in data["batched_core_n4"]] == [
        (backend, b) for backend in ("numpy", "numba") for b in (1, 16, 256)
    ]
    assert [row["episodes"] for row in data["vec_env_n3"]] == [4, 16]
    assert 0 < data["ppo"]["share"] < 1
    # the anchor ran (the dev extra installs the bench extra's mpe2 with its simple_tag_v3)
    assert data["mpe_simple_tag_v3_steps_per_s"] > 0
    # the PPO rows run on every CPU the process was given, as training does, not on one
    import os

    given = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    assert data["ppo_two_threads"]["cpus"] == data["ppo_side_by_side"]["cpus"] == given
    assert all(row["env_steps_per_s"] > 0 for row in data["batched_core_n4"])
    assert {(r["n"], r["prey"]) for r in data["parallel_env"]} == {
        (3, "straight"),
        (3, "reactive"),
        (6, "straight"),
        (6, "reactive"),
    }
    # the TorchRL rows: the native batched env and the PettingZoo wrapper, in the same run
    torchrl = data["torchrl"]
    assert torchrl["B"] == 256 and torchrl["native"] > torchrl["pettingzoo_wrapper"] > 0
    assert "| HuntingTorchRLEnv, B=256, TorchRL collector |" in result.stdout
    # the world's rows, each against the open plane of its backend in the same run
    world = data["world"]
    assert world["B"] == 256 and len(world["rows"]) == 12
    anchors = [r for r in world["rows"] if r["variant"] == "open plane (anchor)"]
    assert [r["x_open_plane"] for r in anchors] == [1.0, 1.0]
    assert all(r["agent_steps_per_s"] > 0 for r in world["rows"])
    assert "| 8 obstacles | numba |" in result.stdout
    written = (tmp_path / "bench.md").read_text()
    assert written.startswith("**--quick: tiny sizes") and "\nMachine:" in written
    assert (tmp_path / "bench.png").stat().st_size > 1000


def test_the_figure_draws_one_line_per_backend():
    import json
    from pathlib import Path

    from hunting_env.speed.throughput import figure

    results = json.loads((Path(__file__).parents[2] / "docs" / "bench" / "bench.json").read_text())
    lines = figure(results).axes[0].get_lines()
    labels = [line.get_label() for line in lines]
    assert "batched core, n=4, numpy" in labels and "batched core, n=4, numba" in labels
    for line in lines[:2]:  # each backend's batch sizes rise along its own line
        xs = list(line.get_xdata())
        assert xs == sorted(xs) and len(xs) == len(set(xs))


def test_the_side_by_side_benchmark_measures_the_tree_it_names():
    # each tree is measured in a process of its own that imports that tree's package
    import os

    from hunting_env.speed import against

    cpu = sorted(os.sched_getaffinity(0))[0]
    figures = against.measure(against.ROOT, cpu, anchor=False)
    assert figures["file"].startswith(str(against.ROOT / "hunting_env"))
    assert figures["single"] > 0 and figures["batched"] > 0 and figures["mpe"] is None
    assert figures["ppo"] > 0 and figures["ppo_memory"] > 0  # the recipes' vector envs
    table = against.markdown(
        {
            "cpu": cpu, "rounds": 1, "backend": figures["backend"],
            "this": figures, "other": figures, "mpe_steps_per_s": 1.0, "single_ratio": 1.0,
            "batched_ratio": 1.0, "ppo_ratio": 1.0, "ppo_memory_ratio": None,
            "single_over_mpe": figures["single"],
            "other_single_over_mpe": figures["single"],
        },
        "57e9161",
    )  # fmt: skip
    assert "| 1.00x |" in table and "Side by side with 57e9161" in table
    assert "vector env of `ppo_memory.yml` (agent-steps/s) |" in table and "| – |" in table


def test_the_side_by_side_benchmark_removes_the_worktree_it_made():
    from hunting_env.speed import against

    with against.checkout("HEAD") as tree:
        assert (tree / "hunting_env" / "speed" / "against.py").is_file()
    assert not tree.exists()
    listed = subprocess.run(
        ["git", "-C", str(against.ROOT), "worktree", "list"], capture_output=True, text=True
    ).stdout
    assert str(tree) not in listed
    with against.checkout(str(against.ROOT)) as same:  # a folder is taken as it is
        assert same == against.ROOT
    assert against.ROOT.exists()
