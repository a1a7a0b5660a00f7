"""The batched core with the real world switched on, against the same core on the open plane in
the same run (``hunting-env speed``; alone: ``python -m hunting_env.speed.world_speed
[--quick] [--out docs/bench]``, which writes ``world.json`` and ``world.md``).

Rows, n = 4, reactive prey, random actions, B = 4096 (256 with ``--quick``), on one pinned core:
the open plane (the anchor); 8 obstacles with robot bodies and the 3 nearest observed (the
``obstacles`` scenario's world); the same in a 150 m arena; noisy, delayed and dropped sensing;
a ring communication graph; a mixed team. Each reports agent-steps/s and its ratio to the
anchor, on both backends.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.config.scenarios import SENSOR_NOISE, WORLD_SCENARIOS

OBSTACLES = {k: v for k, v in WORLD_SCENARIOS["obstacles"].items() if k != "prey_mode"}
VARIANTS: dict[str, dict] = {
    "open plane (anchor)": {},
    "8 obstacles": OBSTACLES,
    "8 obstacles in a 150 m arena": {**OBSTACLES, "arena_half_width": 150.0},
    "noisy, delayed, dropped sensing": {
        "sensing_noise": SENSOR_NOISE,
        "sensing_delay": 3,
        "sensing_dropout": 0.2,
    },
    "ring communication": {"comm_graph": "ring"},
    "mixed team": {"v_max": (20.0, 20.0, 15.0, 15.0), "a_max": (10.0, 10.0, 6.0, 6.0)},
}
"""The configurations measured, as changes to the reactive task of four pursuers."""


def _stepper(changes: dict, batch: int, backend: str):
    """A warmed-up ``BatchedHunting.step`` with random actions for one variant."""
    cfg = HuntingConfig(n_pursuers=4, prey_mode="reactive", max_cycles=10**7, **changes)
    sim = BatchedHunting(cfg, num_envs=batch, seed=0, backend=backend)
    sim.reset()
    actions = np.random.default_rng(0).uniform(-1, 1, (batch, 4, 2))
    for _ in range(2):
        sim.step(actions)  # warm-up: the compiled step
    return lambda: sim.step(actions)


def world_rates(quick: bool) -> dict:
    """Every variant on both backends, with its ratio to the open plane of its backend. The
    variants take turns, round after round, so that a slow spell of the machine falls on all
    of them alike; each reports its median round."""
    batch, calls, rounds = (256, 10, 2) if quick else (4096, 40, 7)
    rows = []
    for backend in ("numba", "numpy"):
        try:
            steppers = {name: _stepper(c, batch, backend) for name, c in VARIANTS.items()}
        except ValueError:  # numba not installed
            continue
        count = calls if backend == "numba" else max(2, calls // 4)
        rates: dict[str, list[float]] = {name: [] for name in VARIANTS}
        for _ in range(rounds):
            for name, step in steppers.items():
                start = time.perf_counter()
                for _ in range(count):
                    step()
                rates[name].append(count * batch * 4 / (time.perf_counter() - start))
        anchor = statistics.median(rates["open plane (anchor)"])
        for name in VARIANTS:
            rate = statistics.median(rates[name])
            rows.append(
                {"variant": name, "backend": backend, "agent_steps_per_s": rate,
                 "x_open_plane": rate / anchor}
            )  # fmt: skip
    return {"B": batch, "n": 4, "rows": rows}


def world_markdown(results: dict) -> list[str]:
    """The table of :func:`world_rates`."""
    lines = [
        "",
        f"| batched core, n={results['n']}, B={results['B']}, reactive | backend "
        "| agent-steps/s | × open plane |",
        "|---|---|---|---|",
    ]
    for row in results["rows"]:
        lines.append(
            f"| {row['variant']} | {row['backend']} | {row['agent_steps_per_s']:,.0f} | "
            f"{row['x_open_plane']:.2f}× |"
        )
    return lines


def main(argv: list[str] | None = None) -> dict:
    import json
    import platform
    from pathlib import Path

    from hunting_env.config.command_line import CommandParser
    from hunting_env.speed.one_core import pin_to_one_core

    parser = CommandParser(
        "python -m hunting_env.speed.world_speed", description=__doc__.splitlines()[0]
    )
    parser.add_argument(
        "--quick", action="store_true", help="B = 256, a few calls: a smoke test, ratios are noise"
    )
    parser.add_argument("--out", default=None, help="folder for world.json and world.md")
    args = parser.parse_args(argv)
    pinning = pin_to_one_core()
    results = world_rates(args.quick)
    results["machine"] = f"{platform.machine()}, {pinning}, numpy {np.__version__}"
    table = f"Machine: {results['machine']}.\n" + "\n".join(world_markdown(results)) + "\n"
    print(table)
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "world.json").write_text(json.dumps(results, indent=2))
        (out / "world.md").write_text(table)
    return results


if __name__ == "__main__":
    main(sys.argv[1:])
