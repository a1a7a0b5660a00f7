"""Throughput of hunting-env against its anchors, measured in one process on one core.

    hunting-env bench                 # full sizes, writes runs/bench/
    hunting-env bench --quick         # tiny sizes (the test suite runs this)

(``python -m hunting_env.benchmarks.throughput`` is the same command.)

Measures, with warm-up and repeated rounds (medians reported):
  * ``ParallelEnv.step`` for n = 3, 6 and straight / reactive prey, beside PettingZoo MPE
    ``simple_tag_v3`` with continuous actions (package ``mpe2``, the ``bench`` extra);
  * the batched core at B = 1, 16, 256, 4096, 65536 for n = 4: env-steps/s, agent-steps/s and
    peak memory of a step (tracemalloc, which sees numpy's buffers);
  * the batched cooperative Lyapunov policy (actions/s).
Threads are pinned to 1 (BLAS, OpenMP) and the process to one CPU where the OS allows.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import hunting_env  # noqa: E402
from hunting_env import BatchedHunting, HuntingConfig  # noqa: E402
from hunting_env.baselines.lyapunov import CooperativeLyapunovPolicy  # noqa: E402
from hunting_env.command_line import CommandParser, output_folder  # noqa: E402


def pin_to_one_core() -> str:
    try:
        core = sorted(os.sched_getaffinity(0))[0]
        os.sched_setaffinity(0, {core})
        return f"pinned to CPU {core}"
    except (AttributeError, OSError):
        return "not pinned (no sched_setaffinity)"


def rate(step: Callable[[], None], calls: int, rounds: int, warmup: int) -> float:
    """Median calls per second of ``step`` over ``rounds`` rounds of ``calls`` calls."""
    for _ in range(warmup):
        step()
    rates = []
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(calls):
            step()
        rates.append(calls / (time.perf_counter() - start))
    return statistics.median(rates)


def parallel_env_rate(n: int, mode: str, calls: int, rounds: int) -> float:
    env = hunting_env.parallel_env(n_pursuers=n, prey_mode=mode, max_cycles=10**7)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents}
    return rate(lambda: env.step(actions), calls, rounds, warmup=max(10, calls // 10))


def mpe_rate(calls: int, rounds: int) -> float | None:
    try:
        from mpe2 import simple_tag_v3
    except ImportError:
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
        from hunting_env.vec_env import HuntingVecEnv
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


def ppo_env_share(timesteps: int, threads: int = 1) -> dict:
    """PPO with the recipe of ``training/hyperparams/ppo.yml`` (its mixture of team sizes and
    tasks, its normalisation and settings) for ``timesteps`` agent-steps with ``threads`` torch
    threads: agent-steps/s end to end, and the fraction of the time spent in the environment."""
    try:
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.vec_env import VecEnvWrapper, VecNormalize

        from hunting_env.training.hyperparams import (
            algo_kwargs_for_sb3,
            load_hyperparams,
            mixture_configs,
            policy_kwargs,
            split,
        )
        from hunting_env.vec_env import HuntingVecEnv
    except ImportError:
        return {"share": None}

    class Timed(VecEnvWrapper):
        seconds = 0.0

        def reset(self):
            start = time.perf_counter()
            obs = self.venv.reset()
            Timed.seconds += time.perf_counter() - start
            return obs

        def step_wait(self):
            start = time.perf_counter()
            out = self.venv.step_wait()
            Timed.seconds += time.perf_counter() - start
            return out

    torch.set_num_threads(threads)
    run, algo_kwargs = split(load_hyperparams("ppo", "mixed"))
    base = HuntingConfig.from_scenario("mixed", **run["env_kwargs"])
    configs = mixture_configs(base, run["mixture"])
    venv = VecNormalize(Timed(HuntingVecEnv(configs, run["n_envs"])), **run["normalize"])
    model = PPO(
        "MlpPolicy",
        venv,
        seed=0,
        device="cpu",
        policy_kwargs=policy_kwargs(run["policy_kwargs"]),
        **algo_kwargs_for_sb3(algo_kwargs),
    )
    start = time.perf_counter()
    model.learn(total_timesteps=timesteps)
    total = time.perf_counter() - start
    return {
        "share": Timed.seconds / total,
        "agent_steps_per_s": model.num_timesteps / total,
        "timesteps": int(model.num_timesteps),
        "threads": threads,
    }


def ppo_side_by_side(timesteps: int, runs: int = 2) -> dict:
    """``runs`` PPO runs at once, one torch thread each, in processes of their own (as
    ``hunting_env.training.train --seeds`` runs seeds): each run's rate and their sum."""
    import multiprocessing

    with multiprocessing.get_context("spawn").Pool(runs) as pool:
        results = pool.starmap(ppo_env_share, [(timesteps, 1)] * runs)
    if any(r["share"] is None for r in results):
        return {"total": None}
    rates = [r["agent_steps_per_s"] for r in results]
    return {"per_run": rates, "total": sum(rates), "timesteps": results[0]["timesteps"]}


def policy_rate(batch: int, n: int, budget: int, rounds: int) -> float:
    cfg = HuntingConfig(n_pursuers=n)
    sim = BatchedHunting(cfg, num_envs=batch, seed=0)
    obs = sim.reset()
    policy = CooperativeLyapunovPolicy(cfg)
    calls = max(3, min(budget // (batch * n), 2000))
    return rate(lambda: policy(obs), calls, rounds, warmup=2) * batch * n


def run(quick: bool) -> dict:
    calls, rounds = (50, 2) if quick else (5000, 5)
    budget = 5_000 if quick else 2_000_000  # env-steps per round, at most 2,000 calls
    batches = (1, 16, 256) if quick else (1, 16, 256, 4096, 65536)
    results: dict = {
        "machine": f"{platform.machine()}, {os.cpu_count()} CPUs, "
        f"Python {platform.python_version()}, "
        f"numpy {np.__version__}",
        "pinning": pin_to_one_core(),
        "mpe_simple_tag_v3_steps_per_s": mpe_rate(calls, rounds),
        "parallel_env": [],
        "batched_core_n4": [],
    }
    mpe = results["mpe_simple_tag_v3_steps_per_s"]
    for n in (3, 6):
        for mode in ("straight", "reactive"):
            steps = parallel_env_rate(n, mode, calls, rounds)
            results["parallel_env"].append(
                {"n": n, "prey": mode, "steps_per_s": steps, "x_mpe": steps / mpe if mpe else None}
            )
    for backend in ("numpy", "numba"):
        for batch in batches:
            try:
                row = batched_core(batch, 4, budget, rounds, backend)
            except ValueError:  # numba not installed
                continue
            row["x_mpe_env_steps"] = row["env_steps_per_s"] / mpe if mpe else None
            results["batched_core_n4"].append(row)
    vec_sizes = (4, 16) if quick else (64, 1024)
    results["vec_env_n3"] = [vec_env_rate(e, budget, rounds) for e in vec_sizes]
    ppo_steps = 1 if quick else 2_000_000  # quick: one rollout of the recipe
    results["ppo"] = ppo_env_share(ppo_steps)
    results["ppo_two_threads"] = ppo_env_share(ppo_steps, threads=2)
    results["ppo_side_by_side"] = ppo_side_by_side(ppo_steps)
    results["cooperative_policy_actions_per_s_B4096_n4"] = policy_rate(
        256 if quick else 4096, 4, budget, rounds
    )
    return results


def markdown(results: dict) -> str:
    mpe = results["mpe_simple_tag_v3_steps_per_s"]
    ratio = lambda x: "n/a" if x is None else f"{x:,.1f}×"  # noqa: E731
    lines = [
        f"Machine: {results['machine']}; {results['pinning']}; threads pinned to 1.",
        "",
        "MPE `simple_tag_v3` (continuous actions), `ParallelEnv.step`: "
        + ("mpe2 not installed" if mpe is None else f"{mpe:,.0f} steps/s"),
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
    parser = CommandParser("hunting-env bench", description=__doc__.split("\n")[0])
    parser.add_argument(
        "--out", default="runs/bench", help="folder for bench.json, bench.md, bench.png"
    )
    parser.add_argument("--quick", action="store_true", help="tiny sizes, for tests")
    args = parser.parse_args(argv)
    try:
        out = output_folder(args.out)
    except ValueError as exc:
        parser.error(str(exc))
    results = run(args.quick)
    table = markdown(results)
    (out / "bench.json").write_text(json.dumps(results, indent=2))
    (out / "bench.md").write_text(table)
    plot(results, out / "bench.png")
    print(table)
    return results


if __name__ == "__main__":
    main()
