"""The default episode's speed, this tree against another commit's, side by side on one core.

    python -m hunting_env.speed.against 57e9161          # a worktree of the commit
    python -m hunting_env.speed.against /path/to/tree    # or a checkout of it

Each round runs one fresh process per tree, pinned to the same CPU, one after the other: the
default single-env step (``hunting_env.parallel_env(n_pursuers=3, prey_mode="reactive")``,
random actions), the batched core (``BatchedHunting``, B = 4096, n = 4, reactive prey, the
compiled step), the SB3 vector envs of the recipes ``ppo.yml`` and ``ppo_memory.yml`` (their
mixtures of 16 configurations, random actions; where the tree has them), and MPE's
``simple_tag_v3`` (the anchor, the ``bench`` extra) in this tree's process. The rounds
alternate which tree goes first; each figure is the best of its rounds
(the least disturbed by the rest of the machine), and the ratios compare the two trees
measured in the same run. Only names both trees have are used: ``hunting_env.parallel_env``,
``BatchedHunting`` and ``HuntingConfig``.
"""

from __future__ import annotations

import contextlib
import inspect
import json
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

from hunting_env.config.command_line import CommandParser, fail
from hunting_env.speed.throughput import rate

ROOT = Path(__file__).resolve().parents[2]
CHILD = (
    r"""
import json, os, statistics, sys, time
for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[var] = "1"
os.sched_setaffinity(0, {int(sys.argv[1])})
import numpy as np
import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from collections.abc import Callable
"""
    + inspect.getsource(rate)
    + r"""
def best(step, calls, rounds):
    return rate(step, calls, rounds, warmup=max(2, calls // 10), best=True)

env = hunting_env.parallel_env(n_pursuers=3, prey_mode="reactive", max_cycles=10**7)
env.reset(seed=0)
rng = np.random.default_rng(0)
actions = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents}
single = best(lambda: env.step(actions), 4000, 3)
cfg = HuntingConfig(n_pursuers=4, prey_mode="reactive", max_cycles=10**7)
sim = BatchedHunting(cfg, num_envs=4096, seed=0)
sim.reset()
batch_actions = np.random.default_rng(0).uniform(-1, 1, (4096, 4, 2))
batched = best(lambda: sim.step(batch_actions), 40, 3) * 4096 * 4
def recipe_rate(name):  # agent-steps/s of a recipe's SB3 vector env; None where it is missing
    try:
        import yaml
        from hunting_env.envs.vec_env import HuntingVecEnv
        try:
            from hunting_env.training.recipes.hyperparams import HYPERPARAMS_DIR, mixture_configs
        except ImportError:  # a tree before 0.4
            from hunting_env.training.hyperparams import HYPERPARAMS_DIR, mixture_configs
        recipe = yaml.safe_load((HYPERPARAMS_DIR / f"{name}.yml").read_text())["default"]
    except (ImportError, OSError):
        return None
    base = HuntingConfig.from_scenario("mixed", **recipe["env_kwargs"])
    venv = HuntingVecEnv(mixture_configs(base, recipe["mixture"]), num_episodes=recipe["n_envs"])
    venv.seed(0)
    venv.reset()
    moves = np.random.default_rng(0).uniform(-1, 1, (venv.num_envs, 2)).astype(np.float32)
    return best(lambda: venv.step(moves), 300, 3) * venv.num_envs

recipes = {name: recipe_rate(name) for name in ("ppo", "ppo_memory")}
mpe = None
if sys.argv[2] == "anchor":
    from mpe2 import simple_tag_v3
    tag = simple_tag_v3.parallel_env(continuous_actions=True, max_cycles=10**7)
    tag.reset(seed=0)
    tag_actions = {a: tag.action_space(a).sample() for a in tag.agents}
    with np.errstate(all="ignore"):
        mpe = best(lambda: tag.step(tag_actions), 1000, 3)
print(json.dumps({"file": hunting_env.__file__, "backend": sim.backend, "single": single,
                  "batched": batched, "mpe": mpe, **recipes}))
"""
)


def measure(tree: Path, cpu: int, anchor: bool) -> dict:
    """One round of ``tree`` in a fresh process on CPU ``cpu`` (its figures as JSON)."""
    env = {**os.environ, "PYTHONPATH": str(tree), "PYTHONDONTWRITEBYTECODE": "1"}
    result = subprocess.run(
        [sys.executable, "-c", CHILD, str(cpu), "anchor" if anchor else "-"],
        env=env,
        capture_output=True,
        text=True,
        cwd=tempfile.gettempdir(),  # so that the tree on PYTHONPATH is the one imported
    )
    if result.returncode != 0:
        raise RuntimeError(f"measuring {tree} failed:\n{result.stderr[-2000:]}")
    figures = json.loads(result.stdout.strip().splitlines()[-1])
    if not Path(figures["file"]).resolve().is_relative_to(tree.resolve()):
        raise RuntimeError(f"{tree}: the process imported {figures['file']} instead")
    return figures


@contextlib.contextmanager
def checkout(spec: str) -> Iterator[Path]:
    """A checkout of ``spec``: a folder as it is, or a detached worktree of a commit, made for
    the comparison and removed after it."""
    if Path(spec).is_dir():
        yield Path(spec)
        return
    folder = Path(tempfile.mkdtemp(prefix="hunting-env-against-")) / spec
    git = ["git", "-C", str(ROOT), "worktree"]
    made = subprocess.run([*git, "add", "--detach", str(folder), spec], capture_output=True)
    if made.returncode != 0:
        reason = made.stderr.decode().strip()
        raise ValueError(f"{spec!r} is neither a folder nor a commit ({reason})")
    try:
        yield folder
    finally:
        subprocess.run([*git, "remove", "--force", str(folder)], capture_output=True)
        shutil.rmtree(folder.parent, ignore_errors=True)


def compare(other: Path, rounds: int) -> dict:
    """The best of ``rounds`` alternating rounds of this tree and ``other``, and the ratios."""
    cpu = sorted(os.sched_getaffinity(0))[0]
    trees = {"this": ROOT, "other": other}
    for tree in trees.values():  # a first round compiles the numba caches
        measure(tree, cpu, anchor=False)
    runs = {name: [] for name in trees}
    for k in range(rounds):
        order = ["this", "other"] if k % 2 == 0 else ["other", "this"]
        for name in order:
            runs[name].append(measure(trees[name], cpu, anchor=name == "this"))
    best = {name: {key: _best(r.get(key) for r in runs[name]) for key in FIGURES} for name in trees}
    mpe = max(r["mpe"] for r in runs["this"])
    return {
        "cpu": cpu,
        "rounds": rounds,
        "backend": runs["this"][0]["backend"],
        "this": best["this"],
        "other": best["other"],
        "mpe_steps_per_s": mpe,
        **{f"{key}_ratio": _ratio(best["this"][key], best["other"][key]) for key in FIGURES},
        "single_over_mpe": best["this"]["single"] / mpe,
        "other_single_over_mpe": best["other"]["single"] / mpe,
    }


FIGURES = ("single", "batched", "ppo", "ppo_memory")
"""What each round measures: the single env, the batched core, and the vector envs of the
recipes ``ppo.yml`` and ``ppo_memory.yml`` (their mixtures, 16 configurations of 4 episodes)."""


def _best(values) -> float | None:
    found = [value for value in values if value is not None]
    return max(found) if found else None


def _ratio(this: float | None, other: float | None) -> float | None:
    return None if this is None or other is None else this / other


def _row(label: str, result: dict, key: str, other: str) -> str:
    this, then, ratio = result["this"][key], result["other"][key], result[f"{key}_ratio"]
    if this is None:
        return ""
    then_text = "–" if then is None else f"{then:,.0f}"
    ratio_text = "–" if ratio is None else f"{ratio:.2f}x"
    return f"| {label} | {this:,.0f} | {then_text} | {ratio_text} |"


def markdown(result: dict, label: str) -> str:
    r = result
    return "\n".join(
        [
            f"Side by side with {label} on CPU {r['cpu']}, best of {r['rounds']} alternating "
            f"rounds ({r['backend']} core):",
            "",
            f"| | this tree | {label} | ratio |",
            "|---|---|---|---|",
            _row("`ParallelEnv.step`, n = 3, reactive (steps/s)", r, "single", label),
            _row("batched core, B = 4096, n = 4 (agent-steps/s)", r, "batched", label),
            _row("SB3 vector env of `ppo.yml` v5 (agent-steps/s)", r, "ppo", label),
            _row("SB3 vector env of `ppo_memory.yml` (agent-steps/s)", r, "ppo_memory", label),
            f"| MPE `simple_tag_v3` in the same run (steps/s) | {r['mpe_steps_per_s']:,.0f} | | |",
            f"| single env over MPE | {r['single_over_mpe']:.1f}x | "
            f"{r['other_single_over_mpe']:.1f}x | |",
        ]
    )


def main(argv: list[str] | None = None) -> int:
    parser = CommandParser(
        "python -m hunting_env.speed.against", description=__doc__.split("\n")[0]
    )
    parser.add_argument("other", help="a commit (a worktree of it is made) or a checkout")
    parser.add_argument("--rounds", type=int, default=4, help="alternating rounds per tree")
    args = parser.parse_args(argv)
    if args.rounds < 1:
        parser.error("--rounds must be >= 1")
    try:
        with checkout(args.other) as other:
            result = compare(other, args.rounds)
    except ValueError as exc:
        return fail(parser.prog, exc)
    print(markdown(result, args.other))
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
