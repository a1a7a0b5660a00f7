"""Cross-play: every pursuer policy against every prey, on the same seeded episodes.

    hunting-env evaluate --crossplay --policy cooperative --policy individual \\
        --learned ppo=hunting_env/training/shipped/ppo_v5 --learned-prey
        prey=runs/train/reactive/ppo_prey_s* \\
        --episodes 100 --out docs/eval/crossplay

The preys are the built-in behaviours by name (``--prey straight``; they are played as the
simulator's own modes, which the prey-side policies of ``baselines.prey_policies`` reproduce)
and learned preys as ``NAME=GLOB`` of ``train --side prey`` runs, played as the agent
``prey_0``. Every pair plays the same seeded episodes of one scenario (``--scenario``,
``reactive`` by default: three pursuers, random starts) with only the prey changed. Metrics per
pair: capture rate with its 95% interval (Wilson for one instance of each side; with several
training seeds, the IQM over the instances' rates with rliable's interval), the hold after
capture and the time to capture. Writes ``crossplay.md``, ``crossplay.json`` and a heat map
``crossplay.png``.
"""

from __future__ import annotations

import glob
import json
import sys
from itertools import product
from pathlib import Path

import numpy as np

from hunting_env import HuntingConfig
from hunting_env.config.command_line import CommandParser, config_changes, fail
from hunting_env.observe.observation import fit_policy
from hunting_env.paper.episodes import play
from hunting_env.training.evaluation.scoring import load_policies, summarise
from hunting_env.training.recipes.arguments import EVAL_SEED
from hunting_env.training.runs.atomic import save_with, write_text

SCRIPTED_PREY = ("straight", "reactive", "reactive_noisy", "random")
"""The built-in preys of the default table."""


def load_preys(scripted: list[str], learned: list[str]) -> dict[str, list]:
    """Prey name to instances: ``None`` for a built-in mode (played by the simulator), or a
    learned prey's ``LearnedPolicy`` (one per training run the glob matches)."""
    from hunting_env.model.prey import prey_behaviour_names

    table: dict[str, list] = {}
    for name in scripted:
        if name not in prey_behaviour_names():
            raise ValueError(f"--prey {name!r}; allowed: {list(prey_behaviour_names())}")
        table[name] = [None]
    for spec in learned:
        name, sep, pattern = spec.partition("=")
        paths = sorted(glob.glob(pattern)) if sep and name else []
        if not paths:
            raise ValueError(f"--learned-prey {spec!r}: expected NAME=GLOB of prey runs")
        from hunting_env.training.runs.policy import LearnedPolicy

        instances = [LearnedPolicy(path) for path in paths]
        wrong = [str(p.run) for p in instances if p.side != "prey"]
        if wrong:
            raise ValueError(f"--learned-prey {spec!r}: {wrong} trained pursuers, not a prey")
        table[name] = instances
    return table


def crossplay(
    pursuers: dict[str, list],
    preys: dict[str, list],
    scenario: str,
    episodes: int,
    seed: int,
    changes: dict | None = None,
) -> list[dict]:
    """One row per (pursuer policy, prey): :func:`evaluate.summarise` of every pair of their
    instances on ``episodes`` seeded episodes of ``scenario`` (with the ``HuntingConfig``
    ``changes``, ``--set``), with ``prey`` naming the prey."""
    base = HuntingConfig.from_scenario(scenario, **(changes or {}))
    rows = []
    for team, prey in product([p for p in pursuers if not p.endswith("@runs")], preys):
        runs = []
        for make, prey_policy in product(pursuers[team], preys[prey]):
            cfg, policy = fit_policy(make(base), base)
            if prey_policy is None:
                runs.append(play(cfg.replace(prey_mode=prey), policy, episodes, seed=seed))
            else:
                runs.append(play(cfg, policy, episodes, seed=seed, prey_policy=prey_policy))
        rows.append({**summarise(team, scenario, runs), "prey": prey})
    return rows


def markdown(rows: list[dict], scenario: str, episodes: int, seed: int) -> str:
    """The cross-play table: a row per pursuer policy, a column per prey."""
    preys = list(dict.fromkeys(r["prey"] for r in rows))
    teams = list(dict.fromkeys(r["policy"] for r in rows))
    cell = {(r["policy"], r["prey"]): r for r in rows}
    lines = [
        f"Capture rate [95% interval], mean time to capture and clean capture (no contact "
        f"up to the capture), scenario `{scenario}`, {episodes} seeded episodes from {seed}, "
        "the same for every pair.",
        "",
        "| pursuers \\ prey | " + " | ".join(preys) + " |",
        "|---|" + "---|" * len(preys),
    ]
    for team in teams:
        entries = []
        for prey in preys:
            r = cell[(team, prey)]
            time = "–" if r["capture_time"] is None else f"{r['capture_time']:.1f} s"
            entries.append(
                f"{r['success']:.0%} [{r['success_low']:.0%}, {r['success_high']:.0%}] · {time}"
                f" · clean {r['clean_success']:.0%}"
            )
        lines.append(f"| {team} | " + " | ".join(entries) + " |")
    return "\n".join(lines) + "\n"


def heat_map(rows: list[dict], path) -> bool:
    """The capture rates as a heat map (``False`` without matplotlib)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    preys = list(dict.fromkeys(r["prey"] for r in rows))
    teams = list(dict.fromkeys(r["policy"] for r in rows))
    success = {(r["policy"], r["prey"]): r["success"] for r in rows}
    grid = np.array([[success[(team, prey)] for prey in preys] for team in teams])
    fig, ax = plt.subplots(figsize=(1.4 * len(preys) + 2, 0.6 * len(teams) + 1.5))
    image = ax.imshow(grid, vmin=0, vmax=1, cmap="viridis", aspect="auto")
    for (i, j), value in np.ndenumerate(grid):
        ax.text(j, i, f"{value:.0%}", ha="center", va="center", color="w" if value < 0.6 else "k")
    ax.set_xticks(range(len(preys)), preys, rotation=25, fontsize=8)
    ax.set_yticks(range(len(teams)), teams, fontsize=8)
    ax.set(xlabel="prey", ylabel="pursuers", title="capture rate")
    fig.colorbar(image, ax=ax, fraction=0.05)
    fig.tight_layout()
    save_with(lambda p: fig.savefig(p, dpi=80, format="png"), path)
    plt.close(fig)
    return True


def main(argv: list[str] | None = None) -> int:
    """Command line (``hunting-env evaluate --crossplay ...``); 2 on a user mistake."""
    parser = CommandParser("hunting-env evaluate --crossplay", description=__doc__.split("\n")[0])
    parser.add_argument(
        "--policy",
        action="append",
        default=[],
        help="a scripted pursuer team; repeat for several (default: cooperative, individual)",
    )
    parser.add_argument("--learned", action="append", default=[], help="NAME=GLOB of team runs")
    parser.add_argument(
        "--prey",
        action="append",
        default=[],
        help=f"a built-in prey by name (default: every one, {', '.join(SCRIPTED_PREY)})",
    )
    parser.add_argument(
        "--learned-prey", action="append", default=[], help="NAME=GLOB of prey runs"
    )
    parser.add_argument("--scenario", default="reactive", help="the episodes' scenario")
    parser.add_argument("--episodes", type=int, default=100, help="seeded episodes per pair")
    parser.add_argument("--seed-base", type=int, default=EVAL_SEED, help="first episode seed")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                        help="a HuntingConfig field (a YAML value) for the scenario")  # fmt: skip
    parser.add_argument("--team-sizes", type=int, nargs="+", default=None,
                        help="a table at each of these team sizes (a learned prey plays "
                        "several with prey_obs_version=1)")  # fmt: skip
    parser.add_output_folder("--out", default="runs/crossplay", help="output folder")
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.seed_base < 0:
        parser.error("--episodes must be >= 1 and --seed-base >= 0")
    if args.team_sizes and any(not 2 <= n <= 32 for n in args.team_sizes):
        parser.error(f"--team-sizes {args.team_sizes}: each must be in [2, 32]")
    out = Path(args.out)
    tables, rows = [], []
    try:
        changes = config_changes(args.set)
        HuntingConfig.from_scenario(args.scenario, **changes)
        pursuers = load_policies(args.policy or ["cooperative", "individual"], args.learned)
        preys = load_preys(args.prey or list(SCRIPTED_PREY), args.learned_prey)
        for n in args.team_sizes or [None]:
            sized = changes if n is None else {**changes, "n_pursuers": n}
            found = crossplay(pursuers, preys, args.scenario, args.episodes, args.seed_base, sized)
            table = markdown(found, args.scenario, args.episodes, args.seed_base)
            tables.append(f"The scenario with {sized}.\n\n{table}" if sized else table)
            rows += [{**row, "team_size": n} for row in found]
            heat_map(found, out / ("crossplay.png" if n is None else f"crossplay_n{n}.png"))
    except ValueError as exc:
        return fail(parser.prog, exc)
    text = "\n".join(tables)
    write_text(out / "crossplay.md", text)
    write_text(out / "crossplay.json", json.dumps({"args": vars(args), "rows": rows}, indent=2))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
