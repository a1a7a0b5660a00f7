"""Evaluate scripted and learned pursuer policies on a suite of scenarios.

    python -m hunting_env.training.evaluate --policy cooperative --policy pure_pursuit \\
        --learned ppo=runs/train/mixed/ppo_s* --episodes 100 --out runs/eval

Policies: the scripted ones by name (``hunting_env.baselines.POLICIES``), the user's own as
``--policy MODULE:CALLABLE`` (a factory of a ``HuntingConfig`` returning a batched policy), and
learned ones as ``NAME=GLOB`` of training-run folders; the runs a glob matches (training
seeds) are aggregated.
Every policy plays the same seeded episodes (seeds from 1,000,000 on, disjoint from training;
``--seed-base 2000000`` plays the validation episodes, for choosing among runs).
``--team-sizes 3 4 5 6 7 8`` plays every randomised scenario at each team size.

Metrics per policy and scenario: success rate (capture within the time limit) with a 95%
interval (Wilson for one policy instance; for several training seeds, the interquartile mean over
seeds with rliable's stratified bootstrap interval), the hold metric (the episode runs on for
10 s after capture; the fraction of that time the whole team is within the capture tolerances),
time to capture (mean over captures, with a 95% bootstrap interval over episodes), collisions
per episode (pursuer-steps in contact with an obstacle, a wall or another pursuer, up to capture
or time-out; the mean with its bootstrap interval), the formation error
(``min(|e_r|/r0, 10) + |e_beta|/pi``, team mean) averaged up to capture or time-out and at
that step, and control effort (mean ``|u|^2`` per pursuer-step). Writes ``results.csv``,
``results.json``, ``results.md``, ``success.png`` and, for learned policies,
``learning_curves.png`` (validation success over agent-steps and wall-clock, with a band
across seeds).
"""

from __future__ import annotations

import csv
import io
import json
import sys
from pathlib import Path

from hunting_env import HuntingConfig
from hunting_env.config.command_line import CommandParser, config_changes, fail
from hunting_env.config.scenarios import WORLD_SCENARIOS
from hunting_env.config.tasks import ARENA_OBSTACLES, FAST_PREY
from hunting_env.core.batched import MAX_NUM_ENVS
from hunting_env.observe.observation import fit_policy
from hunting_env.paper.episodes import HOLD_SECONDS, EpisodeScores, play
from hunting_env.training.evaluation.curves import learning_curves
from hunting_env.training.evaluation.report import markdown, plot, success_figure  # noqa: F401
from hunting_env.training.evaluation.scoring import (  # noqa: F401  (re-exported)
    load_policies,
    rate_interval,
    summarise,
)
from hunting_env.training.recipes.arguments import EVAL_SEED, VALIDATION_SEED
from hunting_env.training.runs.atomic import write_text
from hunting_env.training.runs.resolve import task_prey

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
WORLD_SUITE = tuple(WORLD_SCENARIOS)
"""The real world's scenarios (``--suite world``): obstacles, an arena, noisy and delayed
sensing, a ring of neighbours, a mixed team. A learned policy trained without the world's
observation fields plays them blind: it is given the fields it was trained on, by name
(``observation.fit_policy``), the rest dropped."""
SENSING_TASKS = {
    "reactive delay=1": ("reactive", {"sensing_delay": 1}),
    "reactive delay=2": ("reactive", {"sensing_delay": 2}),
    "reactive delay=3": ("reactive", {"sensing_delay": 3}),
    "straight delay=1": ("straight", {"sensing_delay": 1}),
    "straight delay=3": ("straight", {"sensing_delay": 3}),
    "delayed": ("delayed", {}),
    "reactive dropout=0.8": ("reactive", {"sensing_dropout": 0.8}),
    "reactive_noisy delay=2": ("reactive_noisy", {"sensing_delay": 2}),
    "six_pursuers delay=2": ("six_pursuers", {"sensing_delay": 2}),
    "fast_prey delay=1": ("fast_prey", {"sensing_delay": 1}),
}
"""The sensing suite (``--suite sensing``): measurements that arrive late (``sensing_delay``
control periods) or not at all (``sensing_dropout``), each a scenario with its changes."""
ADVERSARY_TASKS = {
    f"arena{world} prey {speed:g} m/s{', 0.3 s hold' if own else ''}": (
        "arena",
        {"prey_speed": speed, **own, **changes},
    )
    for world, changes in (("", {}), ("+obstacles", ARENA_OBSTACLES))
    for speed, own in FAST_PREY.items()
}
"""The adversary suite (``--suite adversary``): the reactive prey as fast as the team (20 m/s)
and faster (24 and 26 m/s: 1.2 and 1.3 times the pursuers' top speed) in the walled arena,
with and without 8 obstacles, where the team must cut the prey off rather than run it down."""
TASKS = {**SENSING_TASKS, **ADVERSARY_TASKS}
"""Every named task: a scenario with its changes."""
SUITES = {
    "default": SUITE,
    "world": WORLD_SUITE,
    "sensing": tuple(SENSING_TASKS),
    "adversary": tuple(ADVERSARY_TASKS),
    "all": SUITE + WORLD_SUITE,
}


def task_config(task: str, changes: dict | None = None) -> HuntingConfig:
    """The configuration of a suite's task: a scenario's name or a task of :data:`TASKS`,
    with ``changes`` (``--set``) applied last."""
    scenario, own = TASKS.get(task, (task, {}))
    return HuntingConfig.from_scenario(scenario, **{**own, **(changes or {})})


DETERMINISTIC = ("paper_case_a", "paper_case_b", "paper_case_a_unbounded", "paper_case_b_unbounded")


def evaluate(
    policies: dict[str, list],
    scenarios: list[str],
    episodes: int,
    team_sizes: list[int] | None = None,
    seed: int = EVAL_SEED,
    changes: dict | None = None,
) -> list[dict]:
    """One summary row per scenario (and team size) and policy, every policy on the same
    seeded episodes.

    Args:
        policies: name to instance factories ``config -> policy`` (:func:`load_policies`). A
            policy with ``observation_settings`` (a learned one) plays tasks built with its
            observation (version, remembered actions); the dynamics and the seeded episodes
            are the same for all.
        scenarios: scenario names.
        episodes: seeded episodes per scenario (the deterministic paper cases are played once).
        team_sizes: if given, every randomised scenario is played at each of these team sizes
            (rows named ``"<scenario> n=<n>"``); the paper cases keep their three pursuers.
        seed: the first episode's seed (``EVAL_SEED`` for the suite, ``VALIDATION_SEED`` to
            choose among runs).
        changes: ``HuntingConfig`` fields set in every scenario (``--set``).
    """
    tasks = []
    for scenario in scenarios:
        base = task_config(scenario, changes)
        if team_sizes and scenario not in DETERMINISTIC:
            tasks += [(f"{scenario} n={n}", base.replace(n_pursuers=n)) for n in team_sizes]
        else:
            tasks.append((scenario, base))
    rows = []
    jobs = [(t, name) for t in tasks for name in policies if not name.endswith("@runs")]
    for (label, base), name in _progress(jobs):
        count = 1 if label in DETERMINISTIC else episodes
        runs = []
        for make in policies[name]:
            cfg, policy = fit_policy(make(base), base)
            prey = task_prey(label.split(" n=")[0], cfg)  # a task's learned prey plays prey_0
            runs.append(play(cfg, policy, count, seed=seed, prey_policy=prey))
        rows.append(summarise(name, label, runs))
    return rows


def _progress(items: list):
    try:
        from tqdm import tqdm
    except ImportError:
        return items
    return tqdm(items, desc="evaluating", unit="run", leave=False, disable=None)


def build_parser() -> CommandParser:
    """The options of ``hunting-env evaluate``."""
    parser = CommandParser("hunting-env evaluate", description=__doc__.split("\n")[0])
    parser.add_argument(
        "--crossplay",
        action="store_true",
        help="play every pursuer policy against every prey instead (--prey NAME, "
        "--learned-prey NAME=GLOB; see python -m hunting_env.training.evaluation.crossplay --help)",
    )
    parser.add_argument(
        "--best-response",
        metavar="NAME=TEAM",
        help="measure a frozen team's worst case against preys trained to beat it instead "
        "(--budget, --seeds; see python -m hunting_env.training.evaluation.best_response --help)",
    )
    parser.add_argument(
        "--policy",
        action="append",
        default=[],
        help="a scripted policy by name, or MODULE:CALLABLE (a factory of a HuntingConfig that "
        "returns a batched policy); repeat for several (default: cooperative, individual, "
        "pure_pursuit, random; with --crossplay: cooperative, individual)",
    )
    parser.add_argument("--learned", action="append", default=[], help="NAME=GLOB of training runs")
    parser.add_argument(
        "--prey", action="append", default=[], help="with --crossplay: a built-in prey by name"
    )
    parser.add_argument(
        "--learned-prey",
        action="append",
        default=[],
        help="with --crossplay: NAME=GLOB of prey runs",
    )
    parser.add_argument(
        "--scenario",
        action="append",
        default=[],
        help="a scenario; repeat for several (default: the --suite's)",
    )
    parser.add_argument(
        "--suite",
        choices=sorted(SUITES),
        default="default",
        help=f"default: {', '.join(SUITE)}; world: {', '.join(WORLD_SUITE)}; sensing: "
        f"{', '.join(SENSING_TASKS)}; adversary: {', '.join(ADVERSARY_TASKS)}; all: default "
        "and world",
    )
    parser.add_argument("--episodes", type=int, default=100, help="seeded episodes per scenario")
    parser.add_argument(
        "--team-sizes",
        type=int,
        nargs="+",
        default=None,
        help="play every randomised scenario at each of these team sizes (e.g. 3 4 5 6 7 8)",
    )
    parser.add_argument(
        "--seed-base",
        type=int,
        default=EVAL_SEED,
        help=f"first episode seed: {EVAL_SEED} for the test suite, {VALIDATION_SEED} to "
        "choose among runs on validation episodes",
    )
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                        help="a HuntingConfig field (a YAML value) for every scenario")  # fmt: skip
    parser.add_output_folder("--out", default="runs/eval", help="output folder")
    return parser


def write_results(rows: list[dict], args: dict, out: Path, policies: dict, changes: dict) -> str:
    """``results.csv``, ``results.json``, ``results.md`` and the figures in ``out``; returns
    the Markdown table."""
    table = markdown(rows, args["episodes"], args["seed_base"])
    if changes:
        table = f"Every scenario with {changes}.\n\n" + table
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(
        {**r, "success_per_instance": json.dumps(r["success_per_instance"])} for r in rows
    )
    write_text(out / "results.csv", buffer.getvalue())
    write_text(out / "results.json", json.dumps({"args": args, "rows": rows}, indent=2))
    write_text(out / "results.md", table)
    plot(rows, policies, out)
    return table


def main(argv: list[str] | None = None) -> int:
    """Command line: evaluate and write the tables and plots; 2 on a user mistake.
    ``--crossplay`` hands the other options to ``hunting_env.training.evaluation.crossplay``,
    ``--best-response`` all of them to ``hunting_env.training.evaluation.best_response``."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if "--crossplay" in argv:
        from hunting_env.training.evaluation.crossplay import main as crossplay_main

        return crossplay_main([a for a in argv if a != "--crossplay"])
    if any(a == "--best-response" or a.startswith("--best-response=") for a in argv):
        from hunting_env.training.evaluation.best_response import main as best_response_main

        return best_response_main(argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.prey or args.learned_prey:
        parser.error("--prey and --learned-prey choose the opponents of --crossplay: add it")
    if not 1 <= args.episodes <= MAX_NUM_ENVS:  # a scenario's episodes are played at once
        parser.error(f"--episodes {args.episodes}: allowed an integer from 1 to {MAX_NUM_ENVS:,}")
    if args.team_sizes and any(not 2 <= n <= 32 for n in args.team_sizes):
        parser.error(f"--team-sizes {args.team_sizes}: each must be in [2, 32]")
    if args.seed_base < 0:
        parser.error(f"--seed-base {args.seed_base}: allowed a non-negative integer")
    out = Path(args.out)
    try:
        policies = load_policies(
            args.policy or ["cooperative", "individual", "pure_pursuit", "random"], args.learned
        )
        scenarios = args.scenario or list(SUITES[args.suite])
        changes = config_changes(args.set)
        for scenario in scenarios:
            task_config(scenario, changes)
        rows = evaluate(
            policies, scenarios, args.episodes, args.team_sizes, args.seed_base, changes
        )
    except ValueError as exc:
        return fail(parser.prog, exc)
    table = write_results(rows, vars(args), out, policies, changes)
    print(table)
    return 0


__all__ = [
    "EVAL_SEED",
    "HOLD_SECONDS",
    "SUITE",
    "ADVERSARY_TASKS",
    "SENSING_TASKS",
    "TASKS",
    "SUITES",
    "WORLD_SUITE",
    "VALIDATION_SEED",
    "EpisodeScores",
    "evaluate",
    "learning_curves",
    "play",
    "summarise",
]

if __name__ == "__main__":
    sys.exit(main())
