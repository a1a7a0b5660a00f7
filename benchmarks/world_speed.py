"""The batched core with the real world switched on, against the same core on the open plane in
the same run (``hunting-env bench``; alone: ``python -m hunting_env.benchmarks.world_speed``).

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
from hunting_env.scenarios import SENSOR_NOISE, WORLD_SCENARIOS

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


def core_rate(changes: dict, batch: int, backend: str, calls: int, rounds: int) -> float:
    """Median agent-steps/s of ``BatchedHunting.step`` with random actions."""
    cfg = HuntingConfig(n_pursuers=4, prey_mode="reactive", max_cycles=10**7, **changes)
    sim = BatchedHunting(cfg, num_envs=batch, seed=0, backend=backend)
    sim.reset()
    actions = np.random.default_rng(0).uniform(-1, 1, (batch, 4, 2))
    for _ in range(2):
        sim.step(actions)  # warm-up: the compiled step
    rates = []
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(calls):
            sim.step(actions)
        rates.append(calls * batch * 4 / (time.perf_counter() - start))
    return statistics.median(rates)


def world_rates(quick: bool) -> dict:
    """Every variant on both backends, with its ratio to the open plane of its backend."""
    batch, calls, rounds = (256, 10, 2) if quick else (4096, 60, 5)
    rows = []
    for backend in ("numba", "numpy"):
        try:
            anchor = None
            for name, changes in VARIANTS.items():
                rate = core_rate(
                    changes, batch, backend, calls if backend == "numba" else 10, rounds
                )
                anchor = rate if anchor is None else anchor
                rows.append(
                    {"variant": name, "backend": backend, "agent_steps_per_s": rate,
                     "x_open_plane": rate / anchor}
                )  # fmt: skip
        except ValueError:  # numba not installed
            continue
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


if __name__ == "__main__":
    from hunting_env.benchmarks.throughput import pin_to_one_core

    print(pin_to_one_core())
    print("\n".join(world_markdown(world_rates("--quick" in sys.argv))))
