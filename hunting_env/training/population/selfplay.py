"""Self-play: the pursuer team and the prey trained in turn, each against a pool of the other's
past rounds (``hunting-env train --side both``).

    hunting-env train --side both --scenario reactive --rounds 4 --round-timesteps 1000000

Round ``k`` trains the pursuers for ``--round-timesteps`` agent-steps (rounded down to whole
rollouts, one at least) against a pool of the
prey's snapshots of rounds ``1 .. k-1`` and the scripted reactive prey (eq. 26; every prey
that ``--scripted-preys straight,reactive,reactive_noisy,random`` names), then the prey
for as many against a pool of the team's snapshots of rounds ``1 .. k`` and the cooperative
law, so that neither side fits only the other's latest policy (``baselines.registry.Pool``:
each episode meets one member; ``--pool-size K`` keeps only the other side's latest ``K``
rounds). Each side is one ordinary run that goes on from round to round
(``--resume``); after each round both are copied, whole, to ``rounds/<k>/``, and
``selfplay.json`` records the finished rounds, so ``--resume`` continues after the last one.

The team size is the scenario's (three pursuers by default): with the prey's first
observation (``prey_obs_version=0``) the prey observes every pursuer, so a prey policy is tied
to one team size. The pursuers' recipe (``hyperparams/<algo>.yml``, or ``--hyperparams``) is
used with its mixture of team sizes cut to that one (and without its prey behaviours, since
the prey is the agent), its tolerance curriculum ending by a third of the rounds' budget; the
prey's is ``hyperparams/ppo_prey.yml``.
``--set FIELD=VALUE`` changes the task for both sides (``--set prey_action=turn_and_speed``: a
prey that controls its speed, met by the team's pool of scripted preys at their top speed).
A started team (``--init``) trains at the task's tolerances, unless ``--init-curriculum`` keeps
the curriculum for it (for a task it does not capture yet).
``--init RUN`` and ``--init-prey RUN`` start the team and the prey from trained policies (the
shipped ones, say) instead of from scratch; round 1 loads them, later rounds go on from there.
Writes ``<out>/<scenario>/<algo>_selfplay_s<seed>/``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import shutil
import time
from pathlib import Path

import yaml

from hunting_env import HuntingConfig
from hunting_env.training.backends.sb3.train import train
from hunting_env.training.recipes.arguments import Args, run_dir
from hunting_env.training.recipes.hyperparams import load_hyperparams
from hunting_env.training.recipes.starting_points import check_starting_point
from hunting_env.training.runs.atomic import write_text

SCRIPTED_OPPONENTS = {"pursuers": "cooperative", "prey": "reactive"}
"""The scripted member of each side's pool of opponents (the pursuers' by default:
``--scripted-preys`` names every scripted prey of theirs)."""
SNAPSHOT_FILES = ("model.zip", "vecnormalize.pkl", "run.json")


def pursuers_recipe(
    algo: str,
    n_pursuers: int,
    budget: int,
    folder: Path,
    started: bool = False,
    source: str | Path | None = None,
) -> Path:
    """The pursuers' recipe (``source``, ``--hyperparams``, or ``hyperparams/<algo>.yml``; its
    ``default`` section) for self-play: its mixture
    at one team size and without prey behaviours, with as many episodes per configuration as
    keep the recipe's number of pursuer slots, and its tolerance curriculum (if any) ending by a
    third of the pursuers' ``budget``, or none for a ``started`` team (``--init``: it already
    captures at the task's tolerances); written to ``folder``."""
    recipe = load_hyperparams(algo, "default", source)
    before = recipe.get("mixture", {})
    mixture = {k: v for k, v in before.items() if k != "prey_mode"}
    mixture["n_pursuers"] = [n_pursuers]
    # as many pursuer slots per rollout as the recipe's, so that its batch shapes still fit
    slots = recipe["n_envs"] * math.prod(len(v) for k, v in before.items() if k != "n_pursuers")
    slots *= sum(before.get("n_pursuers", [n_pursuers]))
    combos = math.prod(len(v) for k, v in mixture.items() if k != "n_pursuers")
    recipe["n_envs"] = max(1, round(slots / (combos * n_pursuers)))
    recipe.update(mixture=mixture, stages=[])
    if started:
        recipe.pop("tolerance_curriculum", None)
    curriculum = recipe.get("tolerance_curriculum")
    if curriculum:
        curriculum["until"] = max(1, min(curriculum["until"], budget // 3))
    path = folder / f"{algo}_pursuers.yml"
    write_text(path, yaml.safe_dump({"default": recipe}, sort_keys=False))
    return path


def pool_rounds(last: int, pool_size: int) -> range:
    """The rounds ``1 .. last`` whose snapshots join a pool, or only the latest ``pool_size``
    of them (``--pool-size``; 0 keeps every one)."""
    return range(max(1, last - pool_size + 1) if pool_size else 1, last + 1)


def snapshot(run: Path, target: Path) -> None:
    """Copy a run's model, statistics and record to ``target``, whole or not at all."""
    partial = target.with_name(f".{target.name}.partial")
    shutil.rmtree(partial, ignore_errors=True)
    partial.mkdir(parents=True)
    for name in SNAPSHOT_FILES:
        shutil.copy2(run / name, partial / name)
    shutil.rmtree(target, ignore_errors=True)
    partial.rename(target)


OPPONENT = {"pursuers": "prey", "prey": "pursuers"}
"""Each side's opponent: the option of ``Args`` that names its pool."""


def train_turn(
    side: str, sides: dict[str, Args], args: Args, k: int, last: dict, past: list[str], rounds
) -> tuple[Args, Path]:
    """One side's turn of round ``k``: it trains for ``--round-timesteps`` more against its
    pool (the scripted opponent and the snapshots ``past``), from its own last checkpoint
    after round 1, and its run is snapshotted under ``rounds/<k>/<side>``. Returns the turn's
    arguments and its run folder."""
    opponent = OPPONENT[side]
    init = {"pursuers": args.init, "prey": args.init_prey}[side]
    scripted = args.scripted_preys if opponent == "prey" else SCRIPTED_OPPONENTS[opponent]
    turn = dataclasses.replace(
        sides[side],
        **{opponent: ",".join([scripted, *past])},
        timesteps=last[f"{side}_steps"] + args.round_timesteps,
        resume=k > 1,
        init=init if k == 1 else "",
    )
    run = train(turn)
    snapshot(run, rounds / str(k) / side)
    return turn, run


def self_play(args: Args) -> Path:
    """Run (or resume) the rounds of ``args``; returns the self-play folder."""
    folder = run_dir(args)
    for flag, run, side in (
        ("--init", args.init, "pursuers"),
        ("--init-prey", args.init_prey, "prey"),
    ):
        if run:  # before round 1 trains anything
            check_starting_point(Path(run), side, flag)
    state_path = folder / "selfplay.json"
    if args.resume and not state_path.is_file():
        raise ValueError(f"--resume: no self-play record {state_path}")
    started_from = {"pursuers": args.init, "prey": args.init_prey}
    state = (
        json.loads(state_path.read_text())
        if args.resume
        else {"started_from": started_from, "rounds": []}
    )
    folder.mkdir(parents=True, exist_ok=True)
    n = HuntingConfig.from_scenario(args.scenario, **args.changes).n_pursuers
    sides = {
        "pursuers": dataclasses.replace(
            args,
            side="pursuers",
            out=str(folder / "pursuers"),
            hyperparams=str(
                pursuers_recipe(
                    args.algo,
                    n,
                    args.rounds * args.round_timesteps,
                    folder,
                    started=bool(args.init) and not args.init_curriculum,
                    source=args.hyperparams or None,
                )
            ),
            seeds=[],
        ),
        "prey": dataclasses.replace(
            args, side="prey", out=str(folder / "prey"), hyperparams="", seeds=[]
        ),
    }
    for k in range(len(state["rounds"]) + 1, args.rounds + 1):
        began = time.perf_counter()
        last = state["rounds"][-1] if state["rounds"] else {"pursuers_steps": 0, "prey_steps": 0}
        rounds = folder / "rounds"
        # the pursuers meet the prey of the rounds before; the prey meets this round's team too
        past_prey = [str(rounds / str(j) / "prey") for j in pool_rounds(k - 1, args.pool_size)]
        pursuers, team_run = train_turn("pursuers", sides, args, k, last, past_prey, rounds)
        past_teams = [str(rounds / str(j) / "pursuers") for j in pool_rounds(k, args.pool_size)]
        prey, prey_run = train_turn("prey", sides, args, k, last, past_teams, rounds)
        state["rounds"].append(
            {
                "round": k,
                "pursuers_opponents": pursuers.prey.split(","),
                "prey_opponents": prey.pursuers.split(","),
                "pursuers_steps": json.loads((team_run / "run.json").read_text())["timesteps"],
                "prey_steps": json.loads((prey_run / "run.json").read_text())["timesteps"],
                "seconds": time.perf_counter() - began,
            }
        )
        write_text(state_path, json.dumps(state, indent=2))
        print(f"self-play round {k} of {args.rounds} done; wrote {folder / 'rounds' / str(k)}")
    return folder
