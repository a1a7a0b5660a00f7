"""Evaluate scripted and learned pursuer policies on a suite of scenarios.

    python -m training.evaluate --policy cooperative --policy pure_pursuit \\
        --learned ppo=runs/train/mixed/ppo_s* --episodes 100 --out runs/eval

Policies: the scripted ones by name (``baselines.POLICIES``) and learned ones as
``NAME=GLOB`` of training-run folders; the runs a glob matches (training seeds) are aggregated.
Every policy plays the same seeded episodes (seeds from 1,000,000 on, disjoint from training).

Metrics per policy and scenario: success rate (capture within the time limit) with a 95%
interval (Wilson for one policy instance; for several training seeds, the interquartile mean over
seeds with a stratified bootstrap interval, as rliable recommends), time to capture (mean over
captures), the formation error (``min(|e_r|/r0, 10) + |e_beta|/pi``, team mean) averaged over the
episode and at its last step, and control effort (mean ``|u|^2`` per pursuer-step). Writes
``results.csv``, ``results.json``, ``results.md``, ``success.png`` and,
for learned policies, ``learning_curves.png``.
"""

from __future__ import annotations

import argparse
import csv
import glob
import io
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from baselines import POLICIES
from hunting_env import BatchedHunting, HuntingConfig
from training.atomic import save_with, write_text
from training.stats import stratified_bootstrap, wilson_interval

EVAL_SEED = 1_000_000
SUITE = (
    "paper_case_a",
    "paper_case_b",
    "straight",
    "reactive",
    "reactive_noisy",
    "random",
    "six_pursuers",
    "fast_prey",
)
"""The evaluation scenarios; the two paper cases are deterministic and played once."""
DETERMINISTIC = ("paper_case_a", "paper_case_b")


@dataclass
class EpisodeScores:
    """Per-episode results of one policy instance on one scenario."""

    success: np.ndarray
    capture_time: np.ndarray  # NaN where not captured
    formation_error: np.ndarray  # mean over the episode's steps
    final_error: np.ndarray  # at the episode's last step
    effort: np.ndarray


def play(cfg: HuntingConfig, policy, episodes: int, seed: int = EVAL_SEED) -> EpisodeScores:
    """Play ``episodes`` seeded episodes of ``cfg`` at once with a batched ``policy``."""
    sim = BatchedHunting(cfg, num_envs=episodes, seed=seed)
    obs = sim.reset()
    live = np.ones(episodes, dtype=bool)
    steps = np.zeros(episodes)
    error_sum = np.zeros(episodes)
    effort_sum = np.zeros(episodes)
    capture = np.full(episodes, np.nan)
    final_error = np.zeros(episodes)
    for _ in range(cfg.max_cycles):
        actions = np.asarray(policy(obs), dtype=np.float64)
        out = sim.step(actions)
        obs = out.obs
        steps += live
        error_sum += live * out.infos["formation_error"]
        effort_sum += live * (np.clip(actions, -1, 1) ** 2).sum(-1).mean(-1)
        newly = live & out.terminated
        capture[newly] = out.infos["time"][newly]
        final_error = np.where(live, out.infos["formation_error"], final_error)
        live &= ~(out.terminated | out.truncated)
        if not live.any():
            break
    return EpisodeScores(
        success=np.isfinite(capture).astype(float),
        capture_time=capture,
        formation_error=error_sum / steps,
        final_error=final_error,
        effort=effort_sum / steps,
    )


def summarise(policy: str, scenario: str, runs: list[EpisodeScores]) -> dict:
    """One table row from the scores of one or more instances (training seeds) of a policy."""
    success = [r.success for r in runs]
    if len(runs) == 1:
        rate = float(success[0].mean())
        low, high = wilson_interval(int(success[0].sum()), success[0].size)
    else:
        rate, low, high = stratified_bootstrap(success)
    times = np.concatenate([r.capture_time for r in runs])
    times = times[np.isfinite(times)]
    return {
        "policy": policy,
        "scenario": scenario,
        "instances": len(runs),
        "episodes": int(sum(s.size for s in success)),
        "success": rate,
        "success_low": low,
        "success_high": high,
        "capture_time": float(times.mean()) if times.size else None,
        "formation_error": float(np.mean([r.formation_error.mean() for r in runs])),
        "final_error": float(np.mean([r.final_error.mean() for r in runs])),
        "effort": float(np.mean([r.effort.mean() for r in runs])),
    }


def load_policies(scripted: list[str], learned: list[str]) -> dict[str, list]:
    """Policy name to instance factories ``config -> policy`` (several for learned globs)."""
    table: dict[str, list] = {}
    for name in scripted:
        if name not in POLICIES:
            raise ValueError(f"unknown policy {name!r}; allowed: {sorted(POLICIES)} or NAME=GLOB")
        table[name] = [lambda cfg, make=POLICIES[name]: make(cfg)]
    for spec in learned:
        name, sep, pattern = spec.partition("=")
        if not sep or not name or not pattern:
            raise ValueError(f"--learned {spec!r}: expected NAME=GLOB of training-run folders")
        paths = sorted(glob.glob(pattern))
        if not paths:
            raise ValueError(f"--learned {spec!r}: no training run matches {pattern!r}")
        from training.policy import LearnedPolicy

        instances = [LearnedPolicy(path) for path in paths]
        table[name] = [lambda cfg, p=p: p for p in instances]
        table[name + "@runs"] = paths
    return table


def evaluate(policies: dict[str, list], scenarios: list[str], episodes: int) -> list[dict]:
    """One summary row per scenario and policy, every policy on the same seeded episodes."""
    rows = []
    jobs = [(s, name) for s in scenarios for name in policies if not name.endswith("@runs")]
    for scenario, name in _progress(jobs):
        cfg = HuntingConfig.from_scenario(scenario)
        count = 1 if scenario in DETERMINISTIC else episodes
        runs = [play(cfg, make(cfg), count) for make in policies[name]]
        rows.append(summarise(name, scenario, runs))
    return rows


def _progress(items: list):
    try:
        from tqdm import tqdm
    except ImportError:
        return items
    return tqdm(items, desc="evaluating", unit="run", leave=False, disable=None)


def markdown(rows: list[dict], episodes: int) -> str:
    """The evaluation rows as a Markdown table."""
    lines = [
        f"Seeded episodes from {EVAL_SEED} ({episodes} per scenario; the paper cases once). "
        "Success: capture within the time limit, with a 95% interval.",
        "",
        "| scenario | policy | success | 95% interval | capture time (s) | mean formation error "
        "| final formation error | effort |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        time = "–" if r["capture_time"] is None else f"{r['capture_time']:.1f}"
        lines.append(
            f"| {r['scenario']} | {r['policy']} | {r['success']:.0%} | "
            f"[{r['success_low']:.0%}, {r['success_high']:.0%}] | {time} | "
            f"{r['formation_error']:.3f} | {r['final_error']:.3f} | {r['effort']:.3f} |"
        )
    return "\n".join(lines) + "\n"


def plot(rows: list[dict], policies: dict[str, list], out: Path) -> list[Path]:
    """Success rates with intervals, and learning curves of the learned policies' runs."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    written = []
    scenarios = list(dict.fromkeys(r["scenario"] for r in rows))
    names = list(dict.fromkeys(r["policy"] for r in rows))
    fig, ax = plt.subplots(figsize=(max(6, 1.1 * len(scenarios)), 3.8))
    width = 0.8 / len(names)
    for k, name in enumerate(names):
        mine = {r["scenario"]: r for r in rows if r["policy"] == name}
        x = np.arange(len(scenarios)) + k * width
        y = [mine[s]["success"] for s in scenarios]
        err = np.clip(
            [
                [mine[s]["success"] - mine[s]["success_low"] for s in scenarios],
                [mine[s]["success_high"] - mine[s]["success"] for s in scenarios],
            ],
            0.0,
            None,
        )
        ax.bar(x, y, width, yerr=err, capsize=2, label=name)
    ax.set_xticks(np.arange(len(scenarios)) + 0.4 - width / 2, scenarios, rotation=25, fontsize=8)
    ax.set(ylabel="success rate", ylim=(0, 1.05))
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_with(lambda p: fig.savefig(p, dpi=80, format="png"), out / "success.png")
    written.append(out / "success.png")

    curves = {k[: -len("@runs")]: v for k, v in policies.items() if k.endswith("@runs")}
    if curves:
        fig, ax = plt.subplots(figsize=(6, 3.5))
        for name, paths in curves.items():
            for path in paths:
                log = Path(path) / "eval" / "evaluations.npz"
                if log.is_file():
                    data = np.load(log)
                    if "successes" in data:
                        ax.plot(
                            data["timesteps"],
                            data["successes"].mean(axis=1),
                            label=f"{name} {Path(path).name}",
                        )
        ax.set(xlabel="agent-steps", ylabel="evaluation success rate")
        ax.legend(fontsize=7)
        fig.tight_layout()
        save_with(lambda p: fig.savefig(p, dpi=80, format="png"), out / "learning_curves.png")
        written.append(out / "learning_curves.png")
    return written


def main(argv: list[str] | None = None) -> int:
    """Command line: evaluate and write the tables and plots; 2 on a user mistake."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--policy", action="append", default=[], help="a scripted policy by name")
    parser.add_argument("--learned", action="append", default=[], help="NAME=GLOB of training runs")
    parser.add_argument(
        "--scenario", action="append", default=[], help=f"default: {', '.join(SUITE)}"
    )
    parser.add_argument("--episodes", type=int, default=100, help="seeded episodes per scenario")
    parser.add_argument("--out", default="runs/eval", help="output folder")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error("--episodes must be >= 1")
    try:
        policies = load_policies(
            args.policy or ["cooperative", "individual", "pure_pursuit", "random"], args.learned
        )
        scenarios = args.scenario or list(SUITE)
        for scenario in scenarios:
            HuntingConfig.from_scenario(scenario)
        rows = evaluate(policies, scenarios, args.episodes)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    table = markdown(rows, args.episodes)
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    write_text(out / "results.csv", buffer.getvalue())
    write_text(out / "results.json", json.dumps({"args": vars(args), "rows": rows}, indent=2))
    write_text(out / "results.md", table)
    plot(rows, policies, out)
    print(table)
    return 0


__all__ = ["SUITE", "EpisodeScores", "evaluate", "play", "summarise"]

if __name__ == "__main__":
    sys.exit(main())
