"""BenchMARL's runs on the evaluation suite, tabulated as ``hunting-env evaluate`` does.

    python -m hunting_env.training.evaluation.benchmarl_runs runs/benchmarl \
        --out runs/benchmarl/summary.md

Runs in the main environment (it needs rliable, not BenchMARL): it reads the ``suite.npz`` and
``run.json`` that ``hunting_env/training/backends/benchmarl/task.py`` wrote in BenchMARL's
environment under ``<folder>/<algo>_s<seed>/``, and gives one row per algorithm and scenario:
success with the interquartile mean over seeds and rliable's interval (Wilson's for one seed), the
hold metric, and the training budget and wall-clock of the seeds.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np

from hunting_env.paper.episodes import EpisodeScores
from hunting_env.training.evaluation.report import markdown
from hunting_env.training.evaluation.scoring import summarise

SCORE_FIELDS = tuple(EpisodeScores.__dataclass_fields__)


def label(record: dict) -> str:
    """The row name of a run: ``benchmarl_<algo>``, with the task's reward scale where set."""
    scale = record.get("reward_scale")
    return f"benchmarl_{record['algo']}" + ("" if scale is None else f" (reward x {scale:g})")


def load_runs(folder: Path) -> dict[str, list[tuple[dict, dict[str, EpisodeScores]]]]:
    """Row name (:func:`label`) to its seeds' records and per-scenario scores, from every
    ``run.json`` beside a ``suite.npz`` below ``folder``."""
    runs: dict[str, list] = defaultdict(list)
    for record_path in sorted(folder.rglob("run.json")):
        if not (record_path.parent / "suite.npz").is_file():
            continue
        record = json.loads(record_path.read_text())
        data = np.load(record_path.parent / "suite.npz")
        scenarios = sorted({key.split("/")[0] for key in data.files})
        scores = {name: _scores(data, name) for name in scenarios}
        runs[label(record)].append((record, scores))
    return dict(runs)


def _scores(data, name: str) -> EpisodeScores:
    """One scenario's scores; runs written before collisions were counted had none."""
    values = {f: data[f"{name}/{f}"] for f in SCORE_FIELDS if f"{name}/{f}" in data.files}
    values.setdefault("collisions", np.zeros_like(values["success"]))
    clean = values["success"].astype(bool) & (values["collisions"] == 0)
    values.setdefault("clean_success", clean.astype(float))
    return EpisodeScores(**values)


def summary(folder: Path) -> str:
    """The Markdown table of every algorithm's seeds, with a line on each one's budget."""
    runs = load_runs(folder)
    if not runs:
        raise ValueError(f"{folder} holds no BenchMARL run (run.json beside suite.npz)")
    rows, notes, episodes = [], [], 0
    for name, seeds in runs.items():
        records = [record for record, _ in seeds]
        for scenario in seeds[0][1]:
            scores = [by_scenario[scenario] for _, by_scenario in seeds]
            episodes = scores[0].success.size
            rows.append(summarise(name, scenario, scores))
        frames = sorted({r["agent_steps"] for r in records})
        minutes = [r["train_seconds"] / 60 for r in records]
        notes.append(
            f"- {name}: seeds {sorted(r['seed'] for r in records)}, "
            f"{', '.join(f'{f:,}' for f in frames)} agent-steps each, "
            f"{min(minutes):.1f}–{max(minutes):.1f} min of training per seed"
        )
    rows.sort(key=lambda r: (r["scenario"], r["policy"]))
    return markdown(rows, episodes) + "\n" + "\n".join(notes) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m hunting_env.training.evaluation.benchmarl_runs",
        description=__doc__.split("\n")[0],
    )
    parser.add_argument("folder", help="the --out folder of backends/benchmarl/task.py")
    parser.add_argument("--out", default="", help="also write the table to this file")
    args = parser.parse_args(argv)
    try:
        table = summary(Path(args.folder))
    except ValueError as exc:
        parser.error(str(exc))
    if args.out:
        Path(args.out).write_text(table)
    print(table)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
