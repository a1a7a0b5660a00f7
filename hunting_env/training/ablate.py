"""Ablations of the PPO recipe: each row changes one thing in ``hyperparams/ppo.yml``'s
``default`` section and trains several seeds at one budget; the table compares their validation
success (the periodic evaluation on validation seeds, never the test suite's).

    python -m hunting_env.training.ablate --rows recipe no_termination --seeds 0 1 \\
        --timesteps 30000000
    python -m hunting_env.training.ablate --table-only --out runs/ablate  # from finished runs

A row's runs go to ``<out>/<row>/mixed/ppo_s<seed>/`` (the layout of
``hunting_env.training.train``), two seeds side by side by default. ``--baseline ROW=GLOB``
takes a row's runs from elsewhere (runs made before the recipe changed, say).
"""

from __future__ import annotations

import copy
import glob
import sys
from pathlib import Path
from typing import Any

import numpy as np

from hunting_env.config.command_line import CommandParser
from hunting_env.training.recipes.hyperparams import HYPERPARAMS_DIR
from hunting_env.training.runs.atomic import write_text

SENSING_RANDOM = {"sensing_delay_max": 3, "sensing_dropout_max": 0.5}
"""Each episode draws its delay from 0-3 periods and its dropout chance from 0-0.5
(hunting_env.observe.sensing): a quarter of the episodes sense without delay. In the mixture
instead (a configuration per range), the recipe's 16 configurations became 64, and stepping 64
small batches took 4x as long a step as 16 of 4 episodes (the environment then bounds the
training speed)."""
VALIDATION_WITH_DELAY = {
    "validation": ["straight", "reactive", "reactive_noisy", "random", "delayed"]
}
MEMORY_ROWS: dict[str, dict[str, Any]] = {
    "history_4": {"env_kwargs": {"obs_history": 4}, **VALIDATION_WITH_DELAY},
    "sensing_random": {"env_kwargs": SENSING_RANDOM, **VALIDATION_WITH_DELAY},
    "sensing_random_actions_3": {
        "env_kwargs": {**SENSING_RANDOM, "obs_last_actions": 3},
        **VALIDATION_WITH_DELAY,
    },
    "sensing_random_history_2": {
        "env_kwargs": {**SENSING_RANDOM, "obs_history": 2},
        **VALIDATION_WITH_DELAY,
    },
    "sensing_random_history_4": {
        "env_kwargs": {**SENSING_RANDOM, "obs_history": 4},
        **VALIDATION_WITH_DELAY,
    },
}
"""The memory ablation (docs/training.md, "Teams with memory"): measurements that arrive late
or not at all, met by randomising them in training, by remembered actions or observations."""

ROWS: dict[str, dict[str, Any]] = {
    "recipe": {},
    "no_termination": {"env_kwargs": {"terminate_on_capture": False, "capture_bonus": 0.0}},
    "gamma_0.995": {"gamma": 0.995, "normalize": {"gamma": 0.995}},
    "mixed_prey": {"mixture": {"prey_mode": ["mixed"]}},
    "team_reward": {"env_kwargs": {"reward_sharing": "team"}},
    "norm_obs": {"normalize": {"norm_obs": True}},
    "wide_net": {"policy_kwargs": {"net_arch": [128, 128]}},
    "no_curriculum": {"tolerance_curriculum": None},
    "curriculum_5x": {"tolerance_curriculum": {"start_factor": 5.0, "until": 10_000_000}},
    "bonus_300": {"env_kwargs": {"capture_bonus": 300.0}},
    "bonus_1000": {"env_kwargs": {"capture_bonus": 1000.0}},
    "entropy_0.005": {"ent_coef": 0.005},
    "no_entropy": {"ent_coef": 0.0},
    **MEMORY_ROWS,
}
"""Row name to the change it makes to the recipe (mappings are merged one level deep)."""


def row_hyperparams(row: str) -> dict[str, Any]:
    """The recipe's ``default`` section with ``ROWS[row]`` applied, single-stage."""
    import yaml

    recipe = yaml.safe_load((HYPERPARAMS_DIR / "ppo.yml").read_text())["default"]
    params = copy.deepcopy(recipe)
    for key, change in ROWS[row].items():
        if isinstance(change, dict) and isinstance(params.get(key), dict):
            params[key] = {**params[key], **change}
        else:
            params[key] = change
    params["stages"] = []
    return params


def train_row(row: str, seeds: list[int], timesteps: int, out: Path, jobs: int) -> int:
    """Train ``seeds`` of ``row`` side by side; returns the first failing exit code, or 0."""
    import yaml

    from hunting_env.training.train import main as train_main

    folder = out / row
    folder.mkdir(parents=True, exist_ok=True)
    hyperparams = folder / "ppo.yml"
    write_text(hyperparams, yaml.safe_dump({"default": row_hyperparams(row)}, sort_keys=False))
    return train_main(
        [
            "--hyperparams",
            str(hyperparams),
            "--timesteps",
            str(timesteps),
            "--eval-freq",
            str(max(timesteps // 20, 1)),
            "--out",
            str(folder),
            "--seeds",
            *map(str, seeds),
            "--jobs",
            str(jobs),
        ]
    )


def row_scores(runs: list[str], budget: int) -> dict[str, Any]:
    """Validation results of a row's runs at the last evaluation within ``budget``.

    Only the overall rate is read: the runs of the earlier rows predate the per-scenario log
    (``scenario_successes``), and SB3's own log keeps episodes in the order they end, so it
    cannot be split by scenario (the test suite, ``hunting_env.training.evaluate``, gives the
    per-scenario figures)."""
    per_run, best = [], []
    for run in runs:
        log = Path(run) / "eval" / "evaluations.npz"
        if not log.is_file():  # a run still in its first stretch, or one that failed
            continue
        data = np.load(log)
        within = np.flatnonzero(data["timesteps"] <= budget)
        if within.size == 0:
            continue
        rates = data["successes"][within].mean(axis=1)
        per_run.append(float(rates[-1]))
        best.append(float(rates.max()))
    return {"runs": len(per_run), "final": per_run, "best": best}


def table(rows: dict[str, list[str]], budget: int) -> str:
    """The ablation table in Markdown."""
    lines = [
        f"Validation success (periodic evaluation on validation seeds from 2,000,000; 16 "
        f"episodes of each validation scenario at n = 3) at the last evaluation within "
        f"{budget:,} agent-steps, per seed.",
        "",
        "| row | change | seeds | success per seed | best during the run |",
        "|---|---|---|---|---|",
    ]
    for row, runs in rows.items():
        scores = row_scores(runs, budget)
        if not scores["runs"]:
            continue
        lines.append(
            f"| {row} | `{ROWS.get(row, {})}` | {scores['runs']} | "
            f"{', '.join(f'{v:.0%}' for v in scores['final'])} | "
            f"{', '.join(f'{v:.0%}' for v in scores['best'])} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    """Command line: train the rows asked for, then write ``<out>/ablation.md``."""
    parser = CommandParser(
        "python -m hunting_env.training.ablate", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--rows", nargs="+", default=[], help=f"rows to train: {list(ROWS)}")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1], help="training seeds")
    parser.add_argument("--timesteps", type=int, default=30_000_000, help="budget per run")
    parser.add_argument("--jobs", type=int, default=0, help="runs at once; 0 for one per core")
    parser.add_argument("--out", default="runs/ablate", help="folder of the rows' runs")
    parser.add_argument(
        "--baseline", action="append", default=[], help="ROW=GLOB: a row's runs from elsewhere"
    )
    parser.add_argument("--table-only", action="store_true", help="only write the table")
    args = parser.parse_args(argv)
    unknown = [row for row in args.rows if row not in ROWS]
    if unknown:
        parser.error(f"--rows {unknown}: allowed {list(ROWS)}")
    if args.timesteps < 1:
        parser.error("--timesteps must be >= 1")
    out = Path(args.out)
    status = 0
    if not args.table_only:
        for row in args.rows:
            status = status or train_row(row, args.seeds, args.timesteps, out, args.jobs)
    rows: dict[str, list[str]] = {}
    for spec in args.baseline:
        name, sep, pattern = spec.partition("=")
        if not sep:
            parser.error(f"--baseline {spec!r}: expected ROW=GLOB")
        rows[name] = sorted(glob.glob(pattern))
    for row in ROWS:
        found = sorted(glob.glob(str(out / row / "mixed" / "ppo_s*")))
        if found:
            rows.setdefault(row, found)
    text = table(rows, args.timesteps)
    out.mkdir(parents=True, exist_ok=True)
    write_text(out / "ablation.md", text)
    print(text)
    return status


if __name__ == "__main__":
    sys.exit(main())
