"""Several training seeds side by side, each in a process of its own (``train --seeds``)."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import time

from hunting_env.training.recipes.arguments import Args, run_dir


def train_seeds(args: Args, argv: list[str]) -> int:
    """Train ``args.seeds`` in child processes, ``args.jobs`` at once (one per core by default),
    each with the other options of ``argv``; each child's output is appended to
    ``<run>/train.log``.
    Returns the first non-zero exit code, or 0."""
    jobs = args.jobs or os.cpu_count() or 1
    base = _without_seed_options(argv)
    pending, running, status = list(args.seeds), [], 0
    while pending or running:
        while pending and len(running) < jobs:
            seed = pending.pop(0)
            run = run_dir(dataclasses.replace(args, seed=seed))
            run.mkdir(parents=True, exist_ok=True)
            log = (run / "train.log").open("a")
            command = [
                sys.executable,
                "-m",
                "hunting_env.training.train",
                *base,
                "--seed",
                str(seed),
            ]
            command.append("--no-progress-bar")
            print(f"seed {seed}: {' '.join(command[1:])} > {run / 'train.log'}", flush=True)
            running.append((seed, subprocess.Popen(command, stdout=log, stderr=log), log))
        time.sleep(0.5)
        for item in list(running):
            seed, process, log = item
            if process.poll() is not None:
                log.close()
                running.remove(item)
                print(f"seed {seed}: finished with exit code {process.returncode}", flush=True)
                status = status or process.returncode
    return status


def _without_seed_options(argv: list[str]) -> list[str]:
    out, skipping = [], False
    for token in argv:
        name = token.split("=", 1)[0]
        if name in ("--seeds", "--seed", "--jobs"):
            skipping = "=" not in token
            continue
        if skipping and not token.startswith("--"):
            continue
        skipping = False
        out.append(token)
    return out
