"""Beyond the paper: the Lyapunov laws on larger teams from randomised starts.

    python -m hunting_env.paper.sweep --out docs/paper --episodes 100

For ``n = 4, 5, 6, 8`` pursuers and straight, reactive and noisy-reactive prey, plays seeded
episodes (seeds ``seed .. seed + episodes - 1``) with the individual and cooperative laws and
reports success rate, time to capture and the final errors, with the environment's own capture
test (1 m, 0.1 rad, held 1 s) and its default 50 s limit.
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

from hunting_env import HuntingConfig
from hunting_env.baselines.lyapunov import CooperativeLyapunovPolicy, IndividualLyapunovPolicy
from hunting_env.config.command_line import CommandParser
from hunting_env.paper.episodes import run_batch

TEAM_SIZES = (4, 5, 6, 8)
PREY_MODES = ("straight", "reactive", "reactive_noisy")
LAWS = {"individual": IndividualLyapunovPolicy, "cooperative": CooperativeLyapunovPolicy}


def sweep(episodes: int, seed: int, team_sizes=TEAM_SIZES, prey_modes=PREY_MODES) -> list[dict]:
    """One summary row per team size, prey behaviour and law."""
    rows = []
    for n in team_sizes:
        for mode in prey_modes:
            cfg = HuntingConfig(n_pursuers=n, prey_mode=mode)
            for law, make in LAWS.items():
                summary = run_batch(cfg, make(cfg), episodes, seed)
                rows.append({"n": n, "prey": mode, "law": law, **asdict(summary)})
    return rows


def _fmt(value, spec=".1f") -> str:
    return "–" if value is None else format(value, spec)


def markdown_table(rows: list[dict]) -> str:
    """The sweep's rows as Markdown."""
    lines = [
        "| n | prey | law | episodes | success | capture time mean / median (s) "
        "| final mean abs e_r (m) | final mean abs e_beta (rad) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['n']} | {r['prey']} | {r['law']} | {r['episodes']} | {r['success_rate']:.0%} | "
            f"{_fmt(r['capture_time_mean'])} / {_fmt(r['capture_time_median'])} | "
            f"{r['final_err_r']:.2f} | {r['final_err_beta']:.3f} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> list[dict]:
    """Command line: run the sweep and write ``sweep.md`` and ``sweep.json``."""
    parser = CommandParser("python -m hunting_env.paper.sweep", description=__doc__.split("\n")[0])
    parser.add_output_folder(
        "--out", default="runs/paper", help="folder for sweep.md and sweep.json"
    )
    parser.add_argument("--episodes", type=int, default=100, help="seeded episodes per row")
    parser.add_argument("--seed", type=int, default=10_000, help="first evaluation seed")
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.seed < 0:
        parser.error("--episodes must be >= 1 and --seed >= 0")
    out = Path(args.out)
    rows = sweep(args.episodes, args.seed)
    table = markdown_table(rows)
    out.mkdir(parents=True, exist_ok=True)
    (out / "sweep.md").write_text(table)
    (out / "sweep.json").write_text(json.dumps({"args": vars(args), "rows": rows}, indent=2))
    print(table)
    return rows


if __name__ == "__main__":
    main()
