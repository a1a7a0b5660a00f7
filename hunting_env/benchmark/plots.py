"""The leaderboard's figures (the ``plot`` extra): rliable's performance profile of each suite
and the per-task capture of every method."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hunting_env.benchmark.aggregate import capture_matrix
from hunting_env.training.evaluation.stats import seeded_global_rng

TAUS = np.linspace(0.0, 1.0, 41)
"""The capture rates at which the profile is drawn."""


def performance_profile(suite: str, methods: dict[str, list[dict]], path: Path) -> Path:
    """The fraction of a method's (instance, task) scores with capture above each rate, with
    rliable's bootstrap band over instances."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from rliable import library as rly
    from rliable import plot_utils

    scores = {name: capture_matrix(runs) for name, runs in methods.items()}
    with seeded_global_rng(0):  # rliable's bootstrap draws from NumPy's global state
        profiles, intervals = rly.create_performance_profile(scores, TAUS, reps=500)
    palette = plt.get_cmap("tab10")
    colors = {name: palette(k % 10) for k, name in enumerate(scores)}
    figure, axes = plt.subplots(figsize=(7, 4))
    plot_utils.plot_performance_profiles(
        profiles, TAUS, performance_profile_cis=intervals, ax=axes, colors=colors,
        xlabel=r"capture rate $\tau$", ylabel=r"fraction of scores $> \tau$",
    )  # fmt: skip
    handles = [Line2D([], [], color=colors[name], label=name) for name in scores]
    axes.legend(handles=handles, fontsize=7, loc="upper right")
    axes.set_title(f"{suite}: performance profile")
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def task_bars(suite: str, methods: dict[str, list[dict]], path: Path) -> Path:
    """Each method's mean capture on each task, the range over its instances as whiskers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tasks = list(next(iter(methods.values()))[0]["tasks"])
    width = 0.8 / len(methods)
    figure, axes = plt.subplots(figsize=(max(7, 1.2 * len(tasks)), 4))
    for k, (name, runs) in enumerate(methods.items()):
        matrix = capture_matrix(runs)
        mean = matrix.mean(axis=0)
        spread = np.stack([mean - matrix.min(axis=0), matrix.max(axis=0) - mean])
        x = np.arange(len(tasks)) + (k - (len(methods) - 1) / 2) * width
        axes.bar(x, mean, width, yerr=spread, capsize=2, label=name)
    axes.set_xticks(np.arange(len(tasks)), tasks, rotation=30, ha="right", fontsize=8)
    axes.set_ylim(0, 1.05)
    axes.set_ylabel("capture rate")
    axes.set_title(f"{suite}: capture per task")
    axes.legend(fontsize=7, ncol=2)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


__all__ = ["performance_profile", "task_bars"]
