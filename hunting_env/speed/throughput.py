"""Throughput of hunting-env against its anchors, measured in one process on one core.

    hunting-env speed                 # full sizes, writes runs/bench/
    hunting-env speed --quick         # tiny sizes (the test suite runs this)

(``python -m hunting_env.speed.throughput`` is the same command.)

Measures, with warm-up and repeated rounds (medians reported):
  * ``ParallelEnv.step`` for n = 3, 6 and straight / reactive prey, beside PettingZoo MPE
    ``simple_tag_v3`` with continuous actions (package ``mpe2``, the ``bench`` extra);
  * the batched core at B = 1, 16, 256, 4096, 65536 for n = 4: env-steps/s, agent-steps/s and
    peak memory of a step (tracemalloc, which sees numpy's buffers);
  * the batched cooperative Lyapunov policy (actions/s);
  * TorchRL collection with a random policy: the native batched env at B = 4096 beside TorchRL's
    ``PettingZooWrapper`` of the ParallelEnv (``torchrl_speed.py``);
  * the batched core with obstacles, walls, sensing, a ring graph and a mixed team, beside the
    open plane in the same run (``world_speed.py``).
Threads are pinned to 1 (BLAS, OpenMP) and the process to one CPU where the OS allows, except
for PPO, which runs as training does: one run with one torch thread or two, and two runs side by
side (``train --seeds``), on every CPU the process was given.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import hunting_env  # noqa: E402
from hunting_env import BatchedHunting, HuntingConfig  # noqa: E402
from hunting_env.baselines.lyapunov import CooperativeLyapunovPolicy  # noqa: E402
from hunting_env.config.command_line import CommandParser  # noqa: E402
from hunting_env.speed.one_core import pin_to_one_core, unpin  # noqa: E402
from hunting_env.speed.ppo_speed import ppo_env_share, ppo_side_by_side  # noqa: E402
from hunting_env.speed.torchrl_speed import torchrl_markdown, torchrl_rates  # noqa: E402
from hunting_env.speed.world_speed import world_markdown, world_rates  # noqa: E402


def rate(
    step: Callable[[], None], calls: int, rounds: int, warmup: int, best: bool = False
) -> float:
    """Calls per second of ``step`` over ``rounds`` rounds of ``calls`` calls: their median, or
    with ``best`` their highest (the round least disturbed by the rest of the machine)."""
    for _ in range(warmup):
        step()
    rates = []
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(calls):
            step()
        rates.append(calls / (time.perf_counter() - start))
    return max(rates) if best else statistics.median(rates)


def parallel_env_rate(n: int, mode: str, calls: int, rounds: int) -> float:
    env = hunting_env.parallel_env(n_pursuers=n, prey_mode=mode, max_cycles=10**7)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents}
    return rate(lambda: env.step(actions), calls, rounds, warmup=max(10, calls // 10))


def mpe_anchor() -> tuple[object | None, str]:
    """MPE's ``simple_tag_v3`` module, the anchor, and what to print where it is missing:
    ``mpe2`` not installed, or a release of it without ``simple_tag_v3`` (1.2 renamed it to
    ``simple_tag_v4``; the ``bench`` extra pins ``mpe2<1.2`` so that the anchor stays the same)."""
    try:
        import mpe2
    except ImportError:
        return None, "mpe2 not installed (pip install -e '.[bench]')"
    try:
        from mpe2 import simple_tag_v3
    except ImportError:
        version = getattr(mpe2, "__version__", "?")
        return None, f"mpe2 {version} has no simple_tag_v3 (pip install 'mpe2<1.2')"
    return simple_tag_v3, "simple_tag_v3"


def mpe_rate(calls: int, rounds: int) -> float | None:
    simple_tag_v3, _ = mpe_anchor()
    if simple_tag_v3 is None:
        return None
    env = simple_tag_v3.parallel_env(continuous_actions=True, max_cycles=10**7)
    env.reset(seed=0)
    actions = {a: env.action_space(a).sample() for a in env.agents}
    with np.errstate(all="ignore"):  # simple_tag's own bound penalty overflows np.exp far out
        return rate(lambda: env.step(actions), calls, rounds, warmup=max(10, calls // 10))


def batched_core(batch: int, n: int, budget: int, rounds: int, backend: str = "auto") -> dict:
    cfg = HuntingConfig(n_pursuers=n, prey_mode="reactive", max_cycles=10**7)
    sim = BatchedHunting(cfg, num_envs=batch, seed=0, backend=backend)
    sim.reset()
    actions = np.random.default_rng(0).uniform(-1, 1, (batch, n, 2))
    calls = max(3, min(budget // batch, 2000))
    steps_per_s = rate(lambda: sim.step(actions), calls, rounds, warmup=2)
    tracemalloc.start()
    sim.step(actions)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    state_bytes = sum(a.nbytes for a in sim.state)
    return {
        "B": batch,
        "backend": sim.backend,
        "env_steps_per_s": steps_per_s * batch,
        "agent_steps_per_s": steps_per_s * batch * n,
        "us_per_step": 1e6 / steps_per_s,
        "peak_step_memory_mb": (peak + state_bytes) / 2**20,
    }


def vec_env_rate(episodes: int, budget: int, rounds: int) -> dict:
    """SB3 ``HuntingVecEnv`` (n = 3) stepping random actions, auto-resets included."""
    try:
        from hunting_env.envs.vec_env import HuntingVecEnv
    except ImportError:
        return {"episodes": episodes, "env_steps_per_s": None, "agent_steps_per_s": None}
    venv = HuntingVecEnv(HuntingConfig(max_cycles=200), num_episodes=episodes)
    venv.seed(0)
    venv.reset()
    actions = np.random.default_rng(0).uniform(-1, 1, (venv.num_envs, 2)).astype(np.float32)
    calls = max(3, min(budget // episodes, 2000))
    steps = rate(lambda: venv.step(actions), calls, rounds, warmup=2)
    return {
        "episodes": episodes,
        "env_steps_per_s": steps * episodes,
        "agent_steps_per_s": steps * venv.num_envs,
    }


def policy_rate(batch: int, n: int, budget: int, rounds: int) -> float:
    cfg = HuntingConfig(n_pursuers=n)
    sim = BatchedHunting(cfg, num_envs=batch, seed=0)
    obs = sim.reset()
    policy = CooperativeLyapunovPolicy(cfg)
    calls = max(3, min(budget // (batch * n), 2000))
    return rate(lambda: policy(obs), calls, rounds, warmup=2) * batch * n


def say(text: str) -> None:
    """One line of progress on stderr as each row is measured (a full run takes minutes)."""
    print(f"bench: {text}", file=sys.stderr, flush=True)


QUICK_NOTE = (
    "**--quick: tiny sizes, a smoke test of the command. Its figures, and above all its ratios, "
    "are noise (a few milliseconds per row), not measurements; run without --quick.**"
)


def run(quick: bool) -> dict:
    calls, rounds = (50, 2) if quick else (5000, 5)
    budget = 5_000 if quick else 2_000_000  # env-steps per round, at most 2,000 calls
    batches = (1, 16, 256) if quick else (1, 16, 256, 4096, 65536)
    cpus = set(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    results: dict = {
        "machine": f"{platform.machine()}, {os.cpu_count()} CPUs, "
        f"Python {platform.python_version()}, "
        f"numpy {np.__version__}",
        "pinning": pin_to_one_core(),
        "mpe_simple_tag_v3_steps_per_s": mpe_rate(calls, rounds),
        "parallel_env": [],
        "batched_core_n4": [],
        "quick": quick,
    }
    mpe = results["mpe_simple_tag_v3_steps_per_s"]
    say(f"MPE simple_tag_v3 {mpe:,.0f} steps/s" if mpe else "MPE simple_tag_v3 not installed")
    for n in (3, 6):
        for mode in ("straight", "reactive"):
            steps = parallel_env_rate(n, mode, calls, rounds)
            results["parallel_env"].append(
                {"n": n, "prey": mode, "steps_per_s": steps, "x_mpe": steps / mpe if mpe else None}
            )
            say(f"ParallelEnv n={n} {mode}: {steps:,.0f} steps/s")
    for backend in ("numpy", "numba"):
        for batch in batches:
            try:
                row = batched_core(batch, 4, budget, rounds, backend)
            except ValueError:  # numba not installed
                continue
            row["x_mpe_env_steps"] = row["env_steps_per_s"] / mpe if mpe else None
            results["batched_core_n4"].append(row)
            say(f"batched core {backend} B={batch}: {row['agent_steps_per_s']:,.0f} agent-steps/s")
    vec_sizes = (4, 16) if quick else (64, 1024)
    results["vec_env_n3"] = [vec_env_rate(e, budget, rounds) for e in vec_sizes]
    say("SB3 HuntingVecEnv done; PPO next (minutes without --quick)")
    ppo_steps = 1 if quick else 2_000_000  # quick: one rollout of the recipe
    unpin(cpus)  # training is not pinned: a second thread or a second run gets a core of its own
    results["ppo"] = ppo_env_share(ppo_steps)
    say("PPO, one thread done")
    results["ppo_two_threads"] = ppo_env_share(ppo_steps, threads=2)
    say("PPO, two threads done")
    results["ppo_side_by_side"] = ppo_side_by_side(ppo_steps)
    say("PPO, two runs side by side done")
    pin_to_one_core()
    results["cooperative_policy_actions_per_s_B4096_n4"] = policy_rate(
        256 if quick else 4096, 4, budget, rounds
    )
    results["torchrl"] = torchrl_rates(quick)  # on the pinned CPU: "one core"
    say("TorchRL collection done; the world's options next")
    results["world"] = world_rates(quick)
    say("done")
    return results


def markdown(results: dict) -> str:
    mpe = results["mpe_simple_tag_v3_steps_per_s"]
    ratio = lambda x: "n/a" if x is None else f"{x:,.1f}×"  # noqa: E731
    lines = [QUICK_NOTE, ""] if results.get("quick") else []
    lines += [
        f"Machine: {results['machine']}; {results['pinning']}; threads pinned to 1.",
        "",
        "MPE `simple_tag_v3` (continuous actions), `ParallelEnv.step`: "
        + (mpe_anchor()[1] if mpe is None else f"{mpe:,.0f} steps/s"),
        "",
        "| ParallelEnv.step | steps/s | × MPE |",
        "|---|---|---|",
    ]
    for row in results["parallel_env"]:
        lines.append(
            f"| n={row['n']}, {row['prey']} | {row['steps_per_s']:,.0f} | {ratio(row['x_mpe'])} |"
        )
    lines += [
        "",
        "| batched core, n=4, reactive | backend | env-steps/s | agent-steps/s | µs/step "
        "| peak step memory (MB) | env-steps × MPE |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in results["batched_core_n4"]:
        lines.append(
            f"| B={row['B']} | {row['backend']} | {row['env_steps_per_s']:,.0f} | "
            f"{row['agent_steps_per_s']:,.0f} | "
            f"{row['us_per_step']:,.1f} | {row['peak_step_memory_mb']:.1f} | "
            f"{ratio(row['x_mpe_env_steps'])} |"
        )
    lines += ["", "| SB3 HuntingVecEnv, n=3 | env-steps/s | agent-steps/s |", "|---|---|---|"]
    for row in results["vec_env_n3"]:
        if row["env_steps_per_s"] is not None:
            lines.append(
                f"| {row['episodes']} episodes | {row['env_steps_per_s']:,.0f} | "
                f"{row['agent_steps_per_s']:,.0f} |"
            )
    ppo = results["ppo"]
    if ppo["share"] is not None:
        lines += [
            "",
            f"PPO (the ppo.yml recipe, 1 torch thread), {ppo['timesteps']:,} agent-steps: "
            f"{ppo['agent_steps_per_s']:,.0f} agent-steps/s end to end; "
            f"{ppo['share']:.1%} of the time in the environment",
        ]
        two = results["ppo_two_threads"]
        lines.append(
            f"PPO, 2 torch threads: {two['agent_steps_per_s']:,.0f} agent-steps/s "
            f"({two['agent_steps_per_s'] / ppo['agent_steps_per_s']:.2f}x one thread)"
        )
        side = results["ppo_side_by_side"]
        if side["total"] is not None:
            lines.append(
                f"PPO, two runs side by side (1 thread each, as `train --seeds`): "
                f"{', '.join(f'{r:,.0f}' for r in side['per_run'])} agent-steps/s, "
                f"{side['total']:,.0f} together ({side['total'] / ppo['agent_steps_per_s']:.2f}x "
                "one run alone)"
            )
    lines += [
        "",
        f"Cooperative Lyapunov policy, batched: "
        f"{results['cooperative_policy_actions_per_s_B4096_n4']:,.0f} actions/s",
    ]
    lines += torchrl_markdown(results["torchrl"])
    if "world" in results:
        lines += world_markdown(results["world"])
    return "\n".join(lines) + "\n"


def backend_series(rows: list[dict]) -> dict[str, list[dict]]:
    """The batched-core rows split by backend, each sorted by batch size: one line per path."""
    series: dict[str, list[dict]] = {}
    for row in rows:
        series.setdefault(row["backend"], []).append(row)
    return {name: sorted(group, key=lambda r: r["B"]) for name, group in series.items()}


def figure(results: dict):
    """Agent-steps/s of the batched core against the batch size, one line per backend, and
    the MPE anchor; ``None`` without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, ax = plt.subplots(figsize=(5.5, 3.5))
    for backend, rows in backend_series(results["batched_core_n4"]).items():
        ax.loglog(
            [r["B"] for r in rows],
            [r["agent_steps_per_s"] for r in rows],
            "o-",
            label=f"batched core, n=4, {backend}",
        )
    mpe = results["mpe_simple_tag_v3_steps_per_s"]
    if mpe:
        ax.axhline(mpe * 4, color="grey", ls="--", label="MPE simple_tag_v3 (4 agents)")
    ax.set(xlabel="batch size B", ylabel="agent-steps/s")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot(results: dict, path: Path) -> Path | None:
    """:func:`figure`, saved to ``path``."""
    fig = figure(results)
    if fig is None:
        return None
    fig.savefig(path, dpi=80)
    return path


def main(argv: list[str] | None = None) -> dict:
    parser = CommandParser("hunting-env speed", description=__doc__.split("\n")[0])
    parser.add_output_folder(
        "--out", default="runs/bench", help="folder for bench.json, bench.md, bench.png"
    )
    parser.add_argument("--quick", action="store_true", help="tiny sizes, for tests")
    args = parser.parse_args(argv)
    out = Path(args.out)
    results = run(args.quick)
    table = markdown(results)
    out.mkdir(parents=True, exist_ok=True)
    (out / "bench.json").write_text(json.dumps(results, indent=2))
    (out / "bench.md").write_text(table)
    plot(results, out / "bench.png")
    print(table)
    return results


if __name__ == "__main__":
    main()
