"""Train pursuers (or a prey, or both in self-play) on a named scenario: the ``hunting-env
train`` command.

    hunting-env train --algo ppo --seed 0         # the recipe of hyperparams/ppo.yml
    hunting-env train --algo ppo --seeds 0 1      # two seeds side by side
    hunting-env train --algo sac --scenario straight --timesteps 200000
    hunting-env train --side prey --pursuers cooperative   # a prey against the paper's law

(``python -m hunting_env.training.train`` is the same command.) It hands one run to its backend:
Stable-Baselines3 (:mod:`hunting_env.training.backends.sb3.train`, the default), TorchRL
(:mod:`hunting_env.training.backends.torchrl.train`), self-play rounds
(:mod:`hunting_env.training.population.selfplay`) or several seeds side by side
(:mod:`hunting_env.training.recipes.side_by_side`).
"""

from __future__ import annotations

import sys

from hunting_env.config.command_line import fail
from hunting_env.training.backends.sb3 import train as sb3_train
from hunting_env.training.backends.sb3.train import make_vec_env, stage_ends, train  # noqa: F401
from hunting_env.training.recipes.arguments import (  # noqa: F401  (re-exported)
    ALGOS_OF_BACKEND,
    BACKENDS,
    EVAL_SEED,
    SIDES,
    VALIDATION_SEED,
    Args,
    parse_args,
    run_dir,
)


def main(argv: list[str] | None = None) -> int:
    """Command line: train; 2 on a user mistake (unknown scenario, bad hyperparameters)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parse_args(argv)
    if args.backend == "rllib":
        return fail(
            "hunting-env train",
            "--backend rllib runs through the command line: hunting-env train --backend "
            "rllib (or python -m hunting_env.training.backends.rllib.train), in the RLlib "
            "environment",
        )
    if args.seeds:
        from hunting_env.training.recipes.side_by_side import train_seeds

        return train_seeds(args, argv)
    if args.side == "both":
        from hunting_env.training.population.selfplay import self_play as run
    elif args.backend == "torchrl":
        from hunting_env.training.backends.torchrl.train import train as run
    else:
        run = sb3_train.train
    try:
        run(args)
    except ValueError as exc:  # HyperparamError, an unknown scenario, an invalid config field
        return fail("hunting-env train", exc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
