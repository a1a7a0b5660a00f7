"""Learning curves of training runs: validation success over agent-steps and wall-clock."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from hunting_env.training.runs.atomic import save_with


def learning_curves(curves: dict[str, list[str]], path: Path) -> Path | None:
    """Validation success over agent-steps and over wall-clock, one thin line per training
    run and, for several runs, their mean with a 95% bootstrap band (rliable); ``None`` when
    no run has a validation log."""
    import matplotlib.pyplot as plt

    logs = {}
    for name, paths in curves.items():
        for run in paths:
            log = Path(run) / "eval" / "evaluations.npz"
            if log.is_file():
                data = np.load(log)
                if "successes" in data and len(data["timesteps"]):
                    logs.setdefault(name, []).append(data)
    if not logs:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.5), sharey=True)
    for colour, (name, runs) in enumerate(logs.items()):
        tint = f"C{colour}"
        for data in runs:
            rate = data["successes"].mean(axis=1)
            axes[0].plot(data["timesteps"], rate, color=tint, alpha=0.3, lw=0.8)
            if "walltime" in data:
                axes[1].plot(np.asarray(data["walltime"]) / 60, rate, color=tint, alpha=0.3, lw=0.8)
        length = min(len(d["timesteps"]) for d in runs)
        rates = np.stack([d["successes"].mean(axis=1)[:length] for d in runs])
        steps = runs[0]["timesteps"][:length]
        label = f"{name} ({len(runs)} runs)"
        axes[0].plot(steps, rates.mean(axis=0), color=tint, lw=2, label=label)
        if len(runs) > 1:
            low, high = _mean_bands(rates)
            axes[0].fill_between(steps, low, high, color=tint, alpha=0.2)
        if all("walltime" in d for d in runs):
            minutes = np.stack([np.asarray(d["walltime"])[:length] for d in runs]).mean(0) / 60
            axes[1].plot(minutes, rates.mean(axis=0), color=tint, lw=2, label=label)
            if len(runs) > 1:
                axes[1].fill_between(minutes, low, high, color=tint, alpha=0.2)
    axes[0].set(xlabel="agent-steps", ylabel="validation success rate", ylim=(-0.02, 1.02))
    axes[1].set(xlabel="wall-clock (min, mean over runs)")
    axes[0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    save_with(lambda p: fig.savefig(p, dpi=80, format="png"), path)
    plt.close(fig)
    return path


def _mean_bands(rates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """95% bootstrap interval of the mean over runs at each evaluation ``(runs, points)``."""
    from rliable import library as rly

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", "random_state is deprecated", FutureWarning)
        _, intervals = rly.get_interval_estimates(
            {"x": rates},
            lambda x: x.mean(axis=0),
            reps=2000,
            random_state=np.random.RandomState(0),
        )
    return intervals["x"][0], intervals["x"][1]
