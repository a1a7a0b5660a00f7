"""The ``hunting-env`` command line: demo, reproduce, train, evaluate, benchmark, speed, render.

    hunting-env demo                      # the paper's case A, cooperative law: video + figure
    hunting-env render --policy cooperative --scenario reactive --out runs/render/reactive.gif
    hunting-env render --checkpoint runs/train/mixed/ppo_s0 --scenario reactive_noisy hunting-env
    reproduce | train | evaluate | benchmark | speed  [their own options; --help for each]
    hunting-env train --backend rllib --scenario reactive --iterations 20   (RLlib's environment)

Output goes under ``runs/``: ``runs/demo/``, ``runs/paper/``,
``runs/train/<scenario>/<algo>_s<seed>/``,
``runs/eval/``, ``runs/bench/``, ``runs/render/``. A user mistake (an unknown scenario, a missing
checkpoint, a bad argument) ends with one line on stderr and exit status 2, not a traceback.

This module sits above everything else in the project: it imports the baselines, training and
benchmarks only inside the subcommand that needs them.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hunting_env.config.command_line import CommandParser, fail, output_folder

FORWARDED = {
    "reproduce": (
        "hunting_env.paper.reproduce",
        "the paper's figures 3-8, V(t) and metrics table",
    ),
    "train": (
        "hunting_env.training.train",
        "train pursuers (--backend sb3: PPO/SAC; torchrl: MAPPO/IPPO; rllib: RLlib)",
    ),
    "evaluate": ("hunting_env.training.evaluate", "evaluate policies on the scenario suite"),
    "benchmark": (
        "hunting_env.benchmark.command",
        "the benchmark's tiers: --list, play one (--tier), build the leaderboard (--report)",
    ),
    "speed": ("hunting_env.speed.throughput", "the environment's speed against its anchors"),
}
RLLIB_TRAIN = "hunting_env.training.backends.rllib.train"
ALIASES = {"bench": "speed"}
"""Old command names, kept for one release (0.4): ``bench`` is 0.3's name for ``speed``."""


def _policy(name: str | None, checkpoint: str | None, config):
    if checkpoint:
        from hunting_env.training.runs.policy import load_run

        return load_run(checkpoint)
    from hunting_env.baselines import make_policy

    return make_policy(name, config)


def render_command(args: argparse.Namespace) -> list[Path]:
    """Render one episode of a policy or checkpoint on a scenario to a GIF or MP4 file."""
    from hunting_env.config import HuntingConfig
    from hunting_env.envs.video import episode_frames, write_video

    config = HuntingConfig.from_scenario(args.scenario)
    policy = _policy(args.policy, args.checkpoint, config)
    who = Path(args.checkpoint).name if args.checkpoint else args.policy
    out = Path(args.out or f"runs/render/{args.scenario}_{who}_s{args.seed}.{args.format}")
    fps = max(1, round(1.0 / (config.dt * args.every)))
    frames = _progress(
        episode_frames(config, policy, args.seed, args.every, args.size),
        total=config.max_cycles // args.every + 2,
        label="rendering",
    )
    count = write_video(frames, out, fps)
    print(f"wrote {out} ({count} frames, {fps} fps)")
    return [out]


def demo_command(args: argparse.Namespace) -> list[Path]:
    """The main job on its defaults: the paper's case A with the cooperative law."""
    from hunting_env.baselines import CooperativeLyapunovPolicy
    from hunting_env.config import HuntingConfig
    from hunting_env.envs.video import episode_frames, write_video
    from hunting_env.paper import figures as paper_figures
    from hunting_env.paper.episodes import record_episode

    out = Path(args.out)
    config = HuntingConfig.paper_case_a()
    policy = CooperativeLyapunovPolicy(config)
    video = out / f"paper_case_a_cooperative.{args.format}"
    frames = _progress(
        episode_frames(config, policy, args.seed, every=2, size=args.size),
        total=config.max_cycles // 2 + 2,
        label="rendering",
    )
    count = write_video(frames, video, fps=max(1, round(1.0 / (2 * config.dt))))
    record = record_episode(config, policy, args.seed)
    out.mkdir(parents=True, exist_ok=True)
    figures = [
        paper_figures.trajectories(
            record, config.r0, "Case A, cooperative law: trajectories", out / "trajectories.png"
        ),
        paper_figures.errors(record, "Case A, cooperative law: errors", out / "errors.png"),
    ]
    captured = (
        "not captured"
        if record.captured_at is None
        else f"captured at t = {record.captured_at:.1f} s"
    )
    print(f"paper case A, cooperative Lyapunov law: {captured}")
    print(f"wrote {video} ({count} frames)", *(f"wrote {f}" for f in figures), sep="\n")
    return [video, *figures]


def _progress(frames, total: int, label: str):
    try:
        from tqdm import tqdm
    except ImportError:
        return frames
    return tqdm(frames, total=total, desc=label, unit="frame", leave=False, disable=None)


def backend_option(argv: list[str]) -> tuple[str, list[str]]:
    """The value of ``--backend X`` or ``--backend=X`` (``sb3`` when absent), and ``argv``
    without it."""
    for at, token in enumerate(argv):
        if token == "--backend":
            value = argv[at + 1] if at + 1 < len(argv) else ""
            return value, argv[:at] + argv[at + 2 :]
        if token.startswith("--backend="):
            return token.split("=", 1)[1], argv[:at] + argv[at + 1 :]
    return "sb3", argv


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with one subcommand per job."""
    parser = CommandParser("hunting-env", description=__doc__.split("\n")[0])
    from hunting_env import __version__

    parser.add_argument("--version", action="version", version=f"hunting-env {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    demo = commands.add_parser(
        "demo", help="the paper's case A with the cooperative law: video and figures"
    )
    demo.add_output_folder("--out", default="runs/demo", help="output folder")
    demo.add_argument("--format", choices=("gif", "mp4"), default="gif", help="video format")
    demo.add_argument("--seed", type=int, default=0, help="episode seed")
    demo.add_argument("--size", type=int, default=480, help="frame size in pixels")

    render = commands.add_parser(
        "render", help="any policy or checkpoint on any scenario to GIF/MP4"
    )
    who = render.add_mutually_exclusive_group()
    who.add_argument(
        "--policy",
        default="cooperative",
        help="a scripted policy by name, or MODULE:CALLABLE (a factory of a HuntingConfig)",
    )
    who.add_argument("--checkpoint", help="a training-run folder (model.zip, vecnormalize.pkl)")
    render.add_argument("--scenario", default="paper_case_a", help="scenario name")
    render.add_argument("--seed", type=int, default=0, help="episode seed")
    render.add_argument("--out", help="video file (.gif or .mp4); default under runs/render/")
    render.add_argument(
        "--format", choices=("gif", "mp4"), default="gif", help="when --out is not given"
    )
    render.add_argument("--every", type=int, default=1, help="keep every k-th step")
    render.add_argument("--size", type=int, default=480, help="frame size in pixels")

    for name, (module, summary) in FORWARDED.items():
        sub = commands.add_parser(name, help=summary, add_help=False)
        sub.add_argument("rest", nargs=argparse.REMAINDER, help=f"options of python -m {module}")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run ``hunting-env`` with ``argv``; returns the exit status (2 for a user mistake)."""
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in ALIASES:
        print(
            f"hunting-env {argv[0]} is now hunting-env {ALIASES[argv[0]]}; "
            "the old name goes in 0.5",
            file=sys.stderr,
        )
        argv = [ALIASES[argv[0]], *argv[1:]]
    if argv and argv[0] in FORWARDED:
        import importlib

        name, rest = FORWARDED[argv[0]][0], argv[1:]
        if argv[0] == "train":
            # --backend sb3 (the default, hunting_env/training/train.py), torchrl
            # (hunting_env/training/backends/torchrl/train.py, through train.py) or rllib
            # (hunting_env/training/backends/rllib/train.py, which needs no stable-baselines3:
            # the RLlib environment has none)
            backend, without = backend_option(rest)
            if backend not in ("sb3", "torchrl", "rllib"):
                return fail(
                    "hunting-env train", f"--backend {backend!r}; allowed: sb3, torchrl, rllib"
                )
            if backend == "rllib":
                name, rest = RLLIB_TRAIN, without
            elif "-h" in rest or "--help" in rest:  # the options need no learning library
                name = "hunting_env.training.recipes.arguments"
        try:
            module = importlib.import_module(name)
        except ImportError as exc:
            extra = "rllib" if name == RLLIB_TRAIN else "train"
            return fail(
                f"hunting-env {argv[0]}",
                f"{exc.name} is not installed; install the '{extra}' extra (docs/install.md)",
            )
        result = module.main(rest)
        return 0 if result is None or isinstance(result, (dict, list)) else int(result)
    parser = build_parser()
    args = parser.parse_args(argv)
    prog = f"hunting-env {args.command}"
    if getattr(args, "every", 1) < 1 or args.seed < 0:
        return fail(prog, "--every must be >= 1 and --seed >= 0")
    if args.out is not None and not args.out.strip():
        return fail(prog, "--out is empty: name a file or folder")
    if getattr(args, "checkpoint", None) is not None and not args.checkpoint.strip():
        return fail(prog, "--checkpoint is empty: name a training-run folder")
    try:
        if args.command == "demo":
            demo_command(args)
        else:
            if args.out is not None:
                output_folder(Path(args.out).parent)
            render_command(args)
    except (ValueError, ImportError, OSError) as exc:
        return fail(prog, exc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
