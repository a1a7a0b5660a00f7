"""Worst-case capture (exploitability): for a frozen pursuer team, a best-response prey trained
against it for a fixed budget, and the capture rate it drives the team down to.

    hunting-env evaluate --best-response law=cooperative \\
        --best-response ppo=hunting_env/training/shipped/ppo_v5 \\
        --budget 10000000 --seeds 0 1 2 --scenario reactive --out runs/best_response

Each team (``NAME=TEAM``: a scripted policy's name or a trained team's run folder) meets a prey
trained by PPO with the prey's recipe (``hyperparams/ppo_prey.yml``, without its mixture of
prey speeds, in rollouts of :data:`ROLLOUT_SHAPE`) against that team alone, one prey per seed,
for ``--budget`` prey steps; the team is frozen throughout. The scores are played on unseen
seeds (``--seed-base``): the team's capture rate against its scripted prey (the scenario's own)
and against each best response, with Wilson's 95% interval, and the worst and the mean over
the best responses.
``--set FIELD=VALUE`` changes the task (``prey_action=turn_and_speed``, ``prey_v_max=26``,
``arena_half_width=150``, ...) for the prey's training and the scores alike. Writes
``best_response.md`` and ``best_response.json``; the preys' runs go to
``<out>/<NAME>/<scenario>/ppo_prey_s<seed>``.
"""

from __future__ import annotations

import copy
import json
import sys
from pathlib import Path
from typing import Any

from hunting_env import HuntingConfig
from hunting_env.config.command_line import CommandParser, config_changes, fail
from hunting_env.observe.observation import fit_policy
from hunting_env.paper.episodes import play
from hunting_env.training.evaluation.scoring import rate_interval
from hunting_env.training.recipes.arguments import EVAL_SEED
from hunting_env.training.recipes.hyperparams import HYPERPARAMS_DIR
from hunting_env.training.runs.atomic import write_text

ROLLOUT_SHAPE = {"n_envs": 256, "n_steps": 64}
"""The best response's rollouts: 256 episodes of 64 steps where the prey's recipe has 64 of 256,
the same 16,384 samples an update, collected 2.3 times as fast (10,960 against 4,850 prey steps/s
against the shipped team, both cores busy): each step evaluates the frozen team and the prey
once for every episode, so more episodes a step cost little more."""


def prey_recipe(budget: int, changes: dict[str, Any]) -> dict[str, Any]:
    """The best response's recipe: ``ppo_prey.yml``'s ``default`` without its mixture, with
    :data:`ROLLOUT_SHAPE`, the task's ``changes`` in its ``env_kwargs``, ``budget`` prey
    steps."""
    import yaml

    recipe = yaml.safe_load((HYPERPARAMS_DIR / "ppo_prey.yml").read_text())["default"]
    params = copy.deepcopy(recipe)
    params.update(n_timesteps=budget, mixture={}, stages=[], validation=[], **ROLLOUT_SHAPE)
    params["env_kwargs"] = {**params["env_kwargs"], **changes}
    return params


def train_best_responses(
    name: str, team: str, args: Any, changes: dict[str, Any]
) -> tuple[list[Path], float]:
    """Train one best-response prey per seed against ``team`` (reusing those already
    finished); returns their run folders and their training wall-clock, summed over seeds."""
    import yaml

    from hunting_env.training.train import main as train_main

    folder = Path(args.out) / name
    folder.mkdir(parents=True, exist_ok=True)
    recipe = folder / "ppo_prey.yml"
    params = {"default": prey_recipe(args.budget, changes)}
    runs = [folder / args.scenario / f"ppo_prey_s{seed}" for seed in args.seeds]
    done = {seed: _finished_seconds(run, team, params) for seed, run in zip(args.seeds, runs)}
    todo = [seed for seed, seconds in done.items() if seconds is None]
    if len(todo) < len(args.seeds):
        print(f"{name}: reusing the finished best responses of seeds "
              f"{[seed for seed in args.seeds if seed not in todo]} in {folder}")  # fmt: skip
    write_text(recipe, yaml.safe_dump(params))
    status = todo and train_main(
        [
            "--side", "prey", "--pursuers", team, "--scenario", args.scenario,
            "--hyperparams", str(recipe), "--timesteps", str(args.budget),
            "--eval-freq", str(max(args.budget // 5, 1)), "--eval-episodes", "8",
            "--out", str(folder), "--seeds", *map(str, todo), "--jobs", str(args.jobs),
            "--no-progress-bar",
        ]
    )  # fmt: skip
    if status:
        raise ValueError(f"training the best responses to {name} failed (exit code {status})")
    seconds = [_finished_seconds(run, team, params) for run in runs]
    return runs, sum(s or 0.0 for s in seconds)


def _finished_seconds(run: Path, team: str, params: dict) -> float | None:
    """The training wall-clock of a finished best response at ``run`` trained against
    ``team`` with the recipe ``params`` (an interrupted table goes on from it); ``None`` when
    there is none."""
    import yaml

    recipe = run.parent.parent / "ppo_prey.yml"
    try:
        record = json.loads((run / "run.json").read_text())
        same_recipe = yaml.safe_load(recipe.read_text()) == params
    except (OSError, ValueError):
        return None
    finished = (run / "model.zip").is_file() and record["args"].get("pursuers") == team
    return float(record.get("train_seconds", 0.0)) if finished and same_recipe else None


def score_team(
    team: str, preys: list[Path], cfg: HuntingConfig, episodes: int, seed_base: int
) -> dict[str, Any]:
    """The team's capture rate against the task's scripted prey and against each best
    response, on the same ``episodes`` seeded episodes."""
    from hunting_env.training.runs.policy import LearnedPolicy
    from hunting_env.training.runs.resolve import team_policy

    task, policy = fit_policy(team_policy(team, cfg), cfg)
    scripted = play(task, policy, episodes, seed=seed_base)
    rates = [
        play(task, policy, episodes, seed=seed_base, prey_policy=LearnedPolicy(path)).success
        for path in preys
    ]
    per_prey = [rate_interval([outcome])[:3] for outcome in rates]
    return {
        "scripted": rate_interval([scripted.success])[:3],
        "best_responses": per_prey,
        "worst": min(rate for rate, _, _ in per_prey),
        "mean": sum(rate for rate, _, _ in per_prey) / len(per_prey),
    }


def markdown(rows: list[dict[str, Any]], args: Any, changes: dict[str, Any]) -> str:
    """The worst-case capture table."""

    def cell(rate_low_high) -> str:
        rate, low, high = rate_low_high
        return f"{rate:.0%} [{low:.0%}, {high:.0%}]"

    lines = [
        f"Capture rate [Wilson 95% interval] of each frozen team on `{args.scenario}`"
        + (f" with {changes}" if changes else "")
        + f", {args.episodes} seeded episodes from {args.seed_base}: against the scenario's "
        f"scripted prey, and against a best-response prey trained against it for "
        f"{args.budget:,} prey steps (seeds {', '.join(map(str, args.seeds))}).",
        "",
        "| team | scripted prey | best response per seed | worst | mean | training, all seeds |",
        "|---|---|---|---|---|---|",
    ]
    for row in rows:
        per_seed = "; ".join(cell(scores) for scores in row["best_responses"])
        lines.append(
            f"| {row['team']} | {cell(row['scripted'])} | {per_seed} | {row['worst']:.0%} | "
            f"{row['mean']:.0%} | {row['train_seconds'] / 60:.1f} min |"
        )
    return "\n".join(lines) + "\n"


def build_parser() -> CommandParser:
    parser = CommandParser(
        "hunting-env evaluate --best-response", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--best-response", action="append", default=[], metavar="NAME=TEAM",
                        help="a frozen team: a policy name or a team's run folder")  # fmt: skip
    parser.add_argument("--budget", type=int, default=10_000_000, help="prey steps per prey")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2], help="prey seeds")
    parser.add_argument("--jobs", type=int, default=0, help="preys trained at once; 0: per core")
    parser.add_argument("--scenario", default="reactive", help="the task's scenario")
    parser.add_argument("--episodes", type=int, default=100, help="seeded episodes per score")
    parser.add_argument("--seed-base", type=int, default=EVAL_SEED, help="first episode seed")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                        help="a HuntingConfig field (a YAML value) of the task")  # fmt: skip
    parser.add_output_folder("--out", default="runs/best_response", help="output folder")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Command line: train the best responses, score every team, write the table and JSON."""
    parser = build_parser()
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    teams = [spec.partition("=") for spec in args.best_response]
    if not teams or any(not sep or not name or not team for name, sep, team in teams):
        parser.error("--best-response NAME=TEAM is needed (a policy name or a run folder)")
    if args.budget < 1 or args.episodes < 1 or args.seed_base < 0:
        parser.error("--budget and --episodes must be >= 1, --seed-base >= 0")
    if min(args.seeds) < 0:
        parser.error(f"--seeds {min(args.seeds)}: allowed integers >= 0")
    names = [name for name, _, _ in teams]
    if len(set(names)) < len(names):
        twice = sorted({name for name in names if names.count(name) > 1})
        parser.error(f"--best-response {twice[0]}=... is given twice; allowed: one team a NAME")
    from hunting_env.training.runs.resolve import team_policy

    try:
        changes = config_changes(args.set)
        cfg = HuntingConfig.from_scenario(args.scenario, **changes)
        for name, _, team in teams:  # every team found before any prey trains
            try:
                fit_policy(team_policy(team, cfg), cfg)
            except ValueError as exc:
                raise ValueError(f"--best-response {name}={team}: {exc}") from None
        rows = []
        for name, _, team in teams:
            preys, seconds = train_best_responses(name, team, args, changes)
            scores = score_team(team, preys, cfg, args.episodes, args.seed_base)
            rows.append({"team": name, "spec": team, "train_seconds": seconds, **scores})
    except ValueError as exc:
        return fail(parser.prog, exc)
    table = markdown(rows, args, changes)
    out = Path(args.out)
    write_text(out / "best_response.md", table)
    write_text(out / "best_response.json", json.dumps({"args": vars(args), "rows": rows}, indent=2))
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
