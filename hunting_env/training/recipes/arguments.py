"""The ``hunting-env train`` command's options, checked: what the command takes, without the
learning libraries (so that ``hunting-env train --help`` works in any environment)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from hunting_env.config.command_line import CommandParser, add_dataclass_options

EVAL_SEED = 1_000_000
"""The evaluation suite's episodes are seeded from here on: disjoint from training seeds."""
BACKENDS = ("sb3", "rllib", "torchrl")
ALGOS_OF_BACKEND = {
    "sb3": ("ppo", "sac", "recurrent_ppo"),
    "rllib": ("ppo",),
    "torchrl": ("mappo", "ippo"),
}
SIDES = ("pursuers", "prey", "both")
"""Who learns: the pursuer team (one shared policy), or the prey against a given team."""
VALIDATION_SEED = 2_000_000
"""Periodic evaluation during training plays episodes seeded from here on."""


@dataclass
class Args:
    algo: str = "ppo"
    """Algorithm: ppo, sac or recurrent_ppo (--backend sb3); mappo or ippo (--backend torchrl)."""
    scenario: str = "mixed"
    """Scenario name (hunting_env.HuntingConfig.from_scenario)."""
    task: str = ""
    """A benchmark task by name (hunting-env benchmark --list) instead of --scenario: the
    recipe trains on the task's configuration (a recipe's mixture varies its own fields)."""
    set: list[str] = field(default_factory=list)
    """FIELD=VALUE, a HuntingConfig field (a YAML value) for every training and validation
    configuration, once per field: it overrides the recipe's env_kwargs and takes the field
    out of the recipe's mixture (--set prey_speed=16 --set prey_action=turn_and_speed)."""
    seed: int = 0
    """Seed of the run (model, environments, sampling); below 1,000,000."""
    seeds: list[int] = field(default_factory=list)
    """Several seeds, trained side by side in processes of their own (see --jobs)."""
    jobs: int = 0
    """With --seeds: runs at once; 0 for one per core."""
    timesteps: int = 0
    """Agent-steps to train for, what remains rounded down to whole rollouts (n_steps x slots;
    one at least), so that the run stops at or below it; 0 takes n_timesteps from the
    hyperparameter file."""
    hyperparams: str = ""
    """Hyperparameter file, or a shipped recipe's name (ppo_memory, ippo_gru:
    hunting_env/training/recipes/hyperparams/<name>.yml); empty for <algo>.yml there. With --side
    both, the pursuers' recipe (the prey's is ppo_prey.yml)."""
    out: str = "runs/train"
    """Root folder of the runs."""
    eval_freq: int = 0
    """Agent-steps between evaluations; 0 for a tenth of the run."""
    eval_episodes: int = 16
    """Episodes per validation scenario in each periodic evaluation."""
    checkpoints: int = 5
    """How many checkpoints to keep over the run."""
    progress_bar: bool = True
    """Show a progress bar (tqdm and rich)."""
    threads: int = 1
    """Torch threads."""
    resume: bool = False
    """Continue the run in the output folder from its last checkpoint, up to --timesteps."""
    backend: str = "sb3"
    """sb3 (Stable-Baselines3: hunting_env/training/backends/sb3/train.py), torchrl (MAPPO and IPPO:
    hunting_env/training/backends/torchrl/train.py) or rllib (hunting_env/training/backends/rllib/
    train.py, in its own virtual environment)."""
    side: str = "pursuers"
    """Who learns: pursuers (one shared policy), prey (against --pursuers), or both (self-play
    in rounds, each side against a pool of the other's past rounds)."""
    rounds: int = 4
    """With --side both: self-play rounds."""
    round_timesteps: int = 1_000_000
    """With --side both: agent-steps each side trains per round."""
    pool_size: int = 0
    """With --side both: how many of the other side's latest rounds each pool keeps (beside the
    scripted opponent); 0 for every past round."""
    scripted_preys: str = "reactive"
    """With --side both: the scripted preys in the pursuers' pool, comma-separated (straight,
    reactive, reactive_noisy, random), kept there every round beside the learned preys."""
    pursuers: str = "cooperative"
    """With --side prey: the pursuer team, a policy name or a trained run's folder."""
    prey: str = ""
    """With --side pursuers: train against this prey as the agent prey_0 (straight, reactive,
    reactive_noisy, random, or a prey's run folder); empty for the scenario's own prey."""
    init: str = ""
    """Start from this trained run's policy (a run folder or a shipped policy of the same side
    and sizes), then train it with this run's recipe; with --side both, the team's start."""
    init_curriculum: bool = False
    """With --side both and --init: keep the pursuers' tolerance curriculum for the started
    team (wide tolerances first, the task's by a third of the rounds' budget), for a task it
    does not capture yet; without, a started team trains at the task's tolerances."""
    init_prey: str = ""
    """With --side both: the prey's start, a trained prey's run folder (see --init)."""

    @property
    def recipe_section(self) -> str:
        """The recipe's section a run reads: its scenario's, or with ``--task`` the section of
        the scenario the task starts from (``mixed-team`` reads ``mixed_team``)."""
        if self.task:
            from hunting_env.config.tasks import TASKS

            return TASKS[self.task].scenario
        return self.scenario

    @property
    def changes(self) -> dict:
        """``--set`` as ``HuntingConfig`` changes, field name to value; with ``--task``, the
        task's own changes first, so that a recipe's mixture does not vary what the task
        fixes (``mixed-team-prey-14.5`` keeps its 14.5 m/s)."""
        from hunting_env.config.command_line import config_changes

        task = {}
        if self.task:
            from hunting_env.config.tasks import TASKS

            task = dict(TASKS[self.task].changes)
        return {**task, **config_changes(self.set)}


RLLIB_EPILOG = (
    "With --backend rllib (in the RLlib environment, docs/marl.md) the command takes the "
    "options of python -m hunting_env.training.backends.rllib.train instead: --scenario, "
    "--iterations, "
    "--address, --num-env-runners, --num-learners, --batch-size, --epochs, --max-cycles, "
    "--eval-episodes, --seed, --compare, --prey-agent, --out (hunting-env train --backend "
    "rllib --help lists them)."
)


def parse_args(argv: list[str] | None = None) -> Args:
    """``Args`` from the command line, checked."""
    parser = CommandParser(
        "hunting-env train", description="Train pursuers (or a prey) on a named scenario.",
        epilog=RLLIB_EPILOG,
    )  # fmt: skip
    add_dataclass_options(parser, Args)
    args = Args(**vars(parser.parse_args(argv)))
    if args.task:
        if args.scenario != Args.scenario:
            parser.error("--task is a scenario with its changes: give --task or --scenario")
        from hunting_env.config.tasks import TASKS

        if args.task not in TASKS:
            parser.error(f"--task {args.task!r}; allowed: {', '.join(TASKS)}")
        args.scenario = args.task
        spec = TASKS[args.task]
        if spec.prey and args.side == "pursuers" and not args.prey:  # the task's learned prey
            from hunting_env.training import SHIPPED_DIR

            args.prey = str(SHIPPED_DIR / spec.prey)
    try:
        from hunting_env import HuntingConfig

        HuntingConfig.from_scenario(args.scenario, **args.changes)
    except ValueError as exc:
        parser.error(str(exc))
    if args.backend not in BACKENDS:
        parser.error(f"--backend {args.backend!r}; allowed: {', '.join(BACKENDS)}")
    allowed = ALGOS_OF_BACKEND[args.backend]
    if args.algo not in allowed:
        parser.error(
            f"--algo {args.algo!r} with --backend {args.backend}: allowed {', '.join(allowed)}"
        )
    if args.backend == "torchrl" and (args.side != "pursuers" or args.init or args.prey):
        parser.error("--backend torchrl trains the pursuers (no --side, --init or --prey)")
    if args.side not in SIDES:
        parser.error(f"--side {args.side!r}; allowed: {', '.join(SIDES)}")
    if args.rounds < 1 or args.round_timesteps < 1 or args.pool_size < 0:
        parser.error("--rounds and --round-timesteps must be >= 1, --pool-size >= 0")
    if args.init and args.resume and args.side != "both":
        parser.error("--init starts a new run and --resume goes on with one: give one of them")
    if args.hyperparams and args.side == "both":
        from hunting_env.training.recipes.hyperparams import HyperparamError, load_hyperparams

        try:  # the pursuers' recipe, checked before round 1 (self-play reads its default)
            load_hyperparams(args.algo, "default", args.hyperparams)
        except HyperparamError as exc:
            parser.error(f"--hyperparams: {exc}")
    if args.scripted_preys != "reactive" and args.side != "both":
        parser.error("--scripted-preys is the pursuers' pool in self-play: use it with --side both")
    if args.side == "both":
        from hunting_env.model.prey import prey_behaviour_names

        unknown = [p for p in args.scripted_preys.split(",") if p not in prey_behaviour_names()]
        if unknown:
            parser.error(f"--scripted-preys {unknown}: allowed {', '.join(prey_behaviour_names())}")
    if args.init_curriculum and not (args.side == "both" and args.init):
        parser.error("--init-curriculum is for a started self-play team: use it with --side both "
                     "and --init")  # fmt: skip
    if args.init_prey and args.side != "both":
        parser.error("--init-prey is the prey's start in self-play: use it with --side both")
    if args.prey and args.side != "pursuers":
        parser.error("--prey names the pursuers' opponent: use it with --side pursuers")
    for seed in [args.seed, *args.seeds]:
        if not 0 <= seed < EVAL_SEED:
            parser.error(f"--seed {seed}: allowed 0 <= seed < {EVAL_SEED}")
    if args.jobs < 0:
        parser.error(f"--jobs {args.jobs}: allowed an integer >= 0 (0: one per core)")
    if args.timesteps < 0 or args.eval_freq < 0 or args.eval_episodes < 1 or args.threads < 1:
        parser.error("--timesteps and --eval-freq must be >= 0, --eval-episodes and --threads >= 1")
    return args


def main(argv: list[str] | None = None) -> int:
    """``hunting-env train --help``: the options (parsing exits with the help)."""
    parse_args(argv)
    return 0


def run_dir(args: Args) -> Path:
    """``<out>/<scenario>/<algo>_s<seed>`` (``_prey_s``, ``_selfplay_s`` for the other sides):
    where a run writes."""
    learner = {"prey": "_prey", "both": "_selfplay"}.get(args.side, "")
    return Path(args.out) / args.scenario / f"{args.algo}{learner}_s{args.seed}"
