"""``hunting-env benchmark``: list the suites, play one for a method, build the leaderboard.

    hunting-env benchmark --list
    hunting-env benchmark --tier hard --policy cooperative --out runs/benchmark/cooperative
    hunting-env benchmark --tier hard --learned ppo=runs/train/mixed/ppo_s* --out runs/benchmark/ppo
    hunting-env benchmark --tier hard --policy cooperative --seeds calibration --out runs/cal
    hunting-env benchmark --tier hard --suite-version 1 --policy cooperative --out runs/hard_v1
    hunting-env benchmark --report runs/benchmark/*/results/*.json --out runs/leaderboard

``--tier`` takes a tier (easy, medium, hard) or a track (sensing, adversary, world,
generalisation). Each instance (a scripted policy, or each training run a glob matches) writes
one results file, ``<out>/results/<method>.json`` or ``<out>/results/<method>_s<seed>.json``,
and the suite's table and figures go to ``<out>``. ``--suite-version`` plays an earlier version
of a suite (every version stays playable); ``--seeds calibration`` plays a tier's calibration
episodes instead of its test episodes, for the calibration table. ``--report`` reads results
files of any suites and methods and writes the leaderboard (``leaderboard.md``, ``calibration.md``,
``leaderboard.json``, the figures); it refuses results of one suite played at two versions.
"""

from __future__ import annotations

import re
import sys
import time
from pathlib import Path

from hunting_env.benchmark.results import METHOD_PATTERN
from hunting_env.config.command_line import CommandParser, fail
from hunting_env.config.suites import suite_hash
from hunting_env.config.tasks import SEED_SETS, SUITE_VERSIONS, SUITES, TASKS, TIERS
from hunting_env.core.batched import MAX_NUM_ENVS


def list_suites() -> str:
    """The suites, their current versions (the default) and hashes, and their tasks with what
    each tests; then the earlier versions that stay playable."""
    lines, earlier = [], []
    for name, suite in SUITES.items():
        kind = "tier" if name in TIERS else "track"
        lines.append(f"{name} ({kind}, version {suite.version}, hash {suite_hash(name)}): "
                     f"{suite.summary}")  # fmt: skip
        lines += [f"    {task:26s} {TASKS[task].summary}" for task in suite.tasks]
        for version, old in SUITE_VERSIONS[name].items():
            if version != suite.version:
                earlier.append(f"{name} version {version} (hash {suite_hash(name, version)}, "
                               f"--suite-version {version}): {', '.join(old.tasks)}")  # fmt: skip
    return "\n".join(lines + (["", "Earlier versions:", *earlier] if earlier else []))


def build_parser() -> CommandParser:
    parser = CommandParser("hunting-env benchmark", description=__doc__.split("\n")[0])
    parser.add_argument("--list", action="store_true", help="list the suites and their tasks")
    parser.add_argument("--tier", choices=list(SUITES), help="the suite to play")
    parser.add_argument("--suite-version", type=int, default=None, metavar="N",
                        help="the suite's version (default: the current one)")  # fmt: skip
    parser.add_argument("--seeds", choices=SEED_SETS, default="test",
                        help="the test episodes, or a tier's calibration episodes")  # fmt: skip
    parser.add_argument("--policy", action="append", default=[],
                        help="a scripted policy, or MODULE:CALLABLE; repeatable")  # fmt: skip
    parser.add_argument("--learned", action="append", default=[], metavar="NAME=GLOB",
                        help="training runs, one result per run; repeatable (a NAME given "
                             "again adds its runs)")  # fmt: skip
    parser.add_argument("--references", action="store_true",
                        help="every shipped reference: the scripted laws and the shipped teams "
                        "(hunting_env.benchmark.references)")  # fmt: skip
    parser.add_argument("--report", nargs="+", metavar="FILE", help="results files to rank")
    parser.add_argument("--worst-case", metavar="FILE",
                        help="with --report: the worst-case column's file "
                        "(docs/benchmark/worst_case.json)")  # fmt: skip
    parser.add_argument("--episodes", type=int, default=0,
                        help="a quick check with this many episodes a task (not for the "
                        "leaderboard); 0 for each task's own")  # fmt: skip
    parser.add_argument("--no-figures", action="store_true", help="skip the figures")
    parser.add_output_folder("--out", default="runs/benchmark", help="output folder")
    return parser


def _instances(args) -> list[tuple[str, int | None, str | None, object]]:
    """(method, seed, run folder, factory) for every instance the options name."""
    from hunting_env.training.evaluation.scoring import load_policies
    from hunting_env.training.runs.record import read_record

    scripted, learned = list(args.policy), list(args.learned)
    if args.references:
        from hunting_env.benchmark.references import reference_options

        more_scripted, more_learned = reference_options()
        scripted, learned = scripted + more_scripted, learned + more_learned
    table = load_policies(scripted, learned)
    instances = []
    for name, makes in table.items():
        if name.endswith("@runs"):
            continue
        runs = table.get(name + "@runs")
        for k, make in enumerate(makes):
            if runs is None:
                instances.append((name, None, None, make))
                continue
            seed = read_record(Path(runs[k]) / "run.json").seed
            instances.append((name, seed, _run_name(runs[k]), make))
    _refuse_repeated_instances(instances)
    return instances


def _refuse_repeated_instances(instances: list[tuple]) -> None:
    """One results file per (method, seed): two runs of one name and seed would overwrite each
    other's file, so they are refused before any is played."""
    seen: dict[tuple, str | None] = {}
    for method, seed, run, _ in instances:
        if not re.fullmatch(METHOD_PATTERN.strip("^$"), method):
            raise ValueError(
                f"method name {method!r}: allowed letters, digits and _ . + - (it names the "
                "results file); give --policy NAME=MODULE:CALLABLE"
            )
        if (method, seed) in seen:
            first = seen[(method, seed)]
            raise ValueError(
                f"two instances of method {method!r} with seed {seed} ({first or method} and "
                f"{run or method}); allowed: one a (method, seed): give each its own NAME"
            )
        seen[(method, seed)] = run


def _run_name(run: str) -> str:
    """A run folder as a results file names it: relative to the working folder when inside it,
    else its last three parts (``<recipe>/<scenario>/<algo>_s<seed>``), not a machine's path."""
    path = Path(run).resolve()
    try:
        return path.relative_to(Path.cwd()).as_posix()
    except ValueError:
        return "/".join(path.parts[-3:])


def play_command(args) -> int:
    """Play the suite for every instance, write its results file, then the suite's table."""
    from hunting_env.benchmark.play import play_suite
    from hunting_env.benchmark.report import build_report
    from hunting_env.benchmark.results import make_result, write_result
    from hunting_env.config.suites import get_suite, suite_first_seed

    version = get_suite(args.tier, args.suite_version).version  # an unknown one refused here
    suite_first_seed(args.tier, version, args.seeds)  # and seeds it does not have
    out = Path(args.out)
    files = []
    for method, seed, run, make in _instances(args):
        started = time.perf_counter()
        tasks = play_suite(args.tier, make, args.episodes or None, True, version, args.seeds)
        result = make_result(args.tier, method, tasks, seed, run, version, args.seeds)
        name = method if seed is None else f"{method}_s{seed}"
        files.append(write_result(result, out / "results" / f"{name}.json"))
        mean = sum(s["capture"] for s in tasks.values()) / len(tasks)
        print(f"{name}: mean capture {mean:.0%} over {len(tasks)} tasks of {args.tier} in "
              f"{time.perf_counter() - started:.0f} s -> {files[-1]}")  # fmt: skip
    if args.seeds == "calibration":  # read by --report beside the same references' test results
        print(f"calibration results: give them to --report with the test results of {args.tier}")
    elif not args.episodes:
        build_report(files, out, figures=not args.no_figures)
        print((out / "leaderboard.md").read_text())
    return 0


def main(argv: list[str] | None = None) -> int:
    """Command line: ``--list``, ``--tier`` with policies, or ``--report``."""
    parser = build_parser()
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if args.list:
        print(list_suites())
        return 0
    if not 0 <= args.episodes <= MAX_NUM_ENVS:  # a task's episodes are played at once
        parser.error(f"--episodes {args.episodes}: allowed 0 (each task's own) to {MAX_NUM_ENVS:,}")
    if args.report:
        if args.tier or args.policy or args.learned or args.references:
            parser.error("--report builds a leaderboard from files: give no --tier or policies")
        from hunting_env.benchmark.report import build_report

        try:
            build_report(args.report, Path(args.out), not args.no_figures, args.worst_case)
        except ValueError as exc:
            return fail(parser.prog, exc)
        print((Path(args.out) / "leaderboard.md").read_text())
        return 0
    if args.worst_case:
        parser.error("--worst-case goes with --report")
    if not args.tier or not (args.policy or args.learned or args.references):
        parser.error(
            "give --list, --report FILES, or --tier TIER with --policy, --learned or --references"
        )
    try:
        return play_command(args)
    except ValueError as exc:
        return fail(parser.prog, exc)


if __name__ == "__main__":
    sys.exit(main())
