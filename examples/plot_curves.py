"""The learning curves of the examples' runs: the share of training episodes captured (or, with
``--metric episode_return_mean``, their mean return) against agent-steps, one line a run.

    python examples/plot_curves.py docs/eval/stock_trainers/*.json --out curves.png
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

METRICS = {
    "capture_rate": ("captured training episodes", (-0.02, 1.02)),
    "episode_return_mean": ("training episodes' mean return", None),
}
"""What a curve can show (a key of the examples' curve points): its axis label and limits."""


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", nargs="+", help="result.json files of the examples")
    parser.add_argument("--out", default="curves.png")
    parser.add_argument("--metric", choices=sorted(METRICS), default="capture_rate")
    args = parser.parse_args(argv)
    fig, ax = plt.subplots(figsize=(8.5, 3.6))
    for path in args.results:
        result = json.loads(Path(path).read_text())
        points = [
            (point["agent_steps"] / 1e6, point[args.metric])
            for point in result["curve"]
            if point.get(args.metric) is not None
        ]
        if points:
            x, y = zip(*points)
            ax.plot(x, y, alpha=0.8, label=Path(path).stem)  # the file names the run
    ylabel, ylim = METRICS[args.metric]
    ax.set(xlabel="agent-steps (millions)", ylabel=ylabel, ylim=ylim)
    ax.set_title("Hunting-v2, library defaults")
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))  # beside the curves
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return Path(args.out)


if __name__ == "__main__":
    main()
