"""The learning curves of the examples' runs: the share of training episodes captured against
agent-steps, one line a run.

    python examples/plot_curves.py docs/eval/stock_trainers/*.json --out curves.png
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", nargs="+", help="result.json files of the examples")
    parser.add_argument("--out", default="curves.png")
    args = parser.parse_args(argv)
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for path in args.results:
        result = json.loads(Path(path).read_text())
        points = [
            (point["agent_steps"] / 1e6, point["capture_rate"])
            for point in result["curve"]
            if point.get("capture_rate") is not None
        ]
        if points:
            x, y = zip(*points)
            label = f"{result['library']} {result.get('algorithm', result.get('path'))}, "
            ax.plot(x, y, alpha=0.8, label=label + f"seed {result['args']['seed']}")
    ax.set(xlabel="agent-steps (millions)", ylabel="captured training episodes", ylim=(-0.02, 1.02))
    ax.set_title("Hunting-v2, library defaults")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return Path(args.out)


if __name__ == "__main__":
    main()
