"""The evaluation's reports: the Markdown table and the figures of its rows
(``hunting_env.training.evaluate``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hunting_env.paper.episodes import HOLD_SECONDS
from hunting_env.training.evaluation.curves import learning_curves
from hunting_env.training.recipes.arguments import EVAL_SEED
from hunting_env.training.runs.atomic import save_with


def markdown(rows: list[dict], episodes: int, seed: int = EVAL_SEED) -> str:
    """The evaluation rows as a Markdown table."""
    lines = [
        f"Seeded episodes from {seed} ({episodes} per scenario; the paper cases once). "
        "Success: capture within the time limit, with a 95% interval (Wilson for one policy "
        "instance; for several training seeds, the IQM over seeds with rliable's stratified "
        f"bootstrap interval). Hold: the fraction of the {HOLD_SECONDS:.0f} s after capture "
        "with the whole team within the capture tolerances (over captured episodes). Clean "
        "capture: captured with no contact (obstacle, wall or teammate) up to the capture.",
        "",
        "| scenario | policy | success | 95% interval | clean capture | hold | capture time (s) "
        "| mean formation error | final formation error | effort | collisions |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        time = "–" if r["capture_time"] is None else f"{r['capture_time']:.1f}"
        if r.get("capture_time_low") is not None:
            time += f" [{r['capture_time_low']:.1f}, {r['capture_time_high']:.1f}]"
        hold = "–" if r["hold"] is None else f"{r['hold']:.0%}"
        if r.get("hold_low") is not None:
            hold += f" [{r['hold_low']:.0%}, {r['hold_high']:.0%}]"
        lines.append(
            f"| {r['scenario']} | {r['policy']} | {r['success']:.0%} | "
            f"[{r['success_low']:.0%}, {r['success_high']:.0%}] | {clean_cell(r)} | {hold} | "
            f"{time} | "
            f"{r['formation_error']:.3f} | {r['final_error']:.3f} | {r['effort']:.3f} | "
            f"{r['collisions']:.2f} [{r['collisions_low']:.2f}, {r['collisions_high']:.2f}] |"
        )
    return "\n".join(lines) + "\n"


def clean_cell(row: dict) -> str:
    """The clean-capture rate of a row with its interval, for the tables."""
    return (
        f"{row['clean_success']:.0%} "
        f"[{row['clean_success_low']:.0%}, {row['clean_success_high']:.0%}]"
    )


def success_figure(rows: list[dict]):
    """The success rate of every policy on every scenario, with its interval, as bars (a
    matplotlib figure; ``None`` without matplotlib)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    scenarios = list(dict.fromkeys(r["scenario"] for r in rows))
    names = list(dict.fromkeys(r["policy"] for r in rows))
    fig, ax = plt.subplots(figsize=(max(6, 1.1 * len(scenarios)), 3.8))
    width = 0.8 / len(names)
    for k, name in enumerate(names):
        mine = {r["scenario"]: r for r in rows if r["policy"] == name}
        x = np.arange(len(scenarios)) + k * width
        y = [mine[s]["success"] for s in scenarios]
        err = np.clip(
            [
                [mine[s]["success"] - mine[s]["success_low"] for s in scenarios],
                [mine[s]["success_high"] - mine[s]["success"] for s in scenarios],
            ],
            0.0,
            None,
        )
        ax.bar(x, y, width, yerr=err, capsize=2, label=name)
    ax.set_xticks(np.arange(len(scenarios)) + 0.4 - width / 2, scenarios, rotation=25, fontsize=8)
    ax.set(
        xlabel="scenario",
        ylabel="success rate",
        ylim=(0, 1.05),
        title="capture within the time limit (95% intervals)",
    )
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def plot(rows: list[dict], policies: dict[str, list], out: Path) -> list[Path]:
    """Success rates with intervals, and learning curves of the learned policies' runs."""
    figure = success_figure(rows)
    if figure is None:
        return []
    save_with(lambda p: figure.savefig(p, dpi=80, format="png"), out / "success.png")
    import matplotlib.pyplot as plt

    plt.close(figure)
    written = [out / "success.png"]

    curves = {k[: -len("@runs")]: v for k, v in policies.items() if k.endswith("@runs")}
    figure = learning_curves(curves, out / "learning_curves.png")
    if figure is not None:
        written.append(figure)
    return written


__all__ = ["clean_cell", "markdown", "plot", "success_figure"]
