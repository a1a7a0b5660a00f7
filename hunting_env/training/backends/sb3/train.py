"""One training run with Stable-Baselines3 on a named scenario (``hunting-env train``,
``--backend sb3``: :mod:`hunting_env.training.train` is the command).

One shared policy acts for every pursuer (parameter sharing) through ``HuntingVecEnv``, the batched
core as an SB3 ``VecEnv``. Hyperparameters come from
``hunting_env/training/recipes/hyperparams/<algo>.yml`` (RL Zoo's layout); a section's ``mixture``
trains one policy over every combination of the listed config values at once (team sizes, prey
behaviours, prey speeds), and its ``validation`` names the scenarios of the periodic evaluation. A
run writes, under ``<out>/<scenario>/<algo>_s<seed>/``: ``model.zip``, ``vecnormalize.pkl``
(observation and reward statistics), ``run.json`` (everything needed to rebuild and reload the run:
task, hyperparameters, seed, versions, time and steps), periodic ``checkpoints/``,
``eval/evaluations.npz`` with success rates (overall and per validation scenario) and wall-clock,
``best/`` and TensorBoard logs in ``tb/``. The same seed gives the same run. Periodic evaluation
plays the validation seeds (from 2,000,000), disjoint from the training seeds (below 1,000,000) and
from the evaluation suite's (from 1,000,000), so that choosing a run never looks at test episodes.

With ``--side prey`` the learner is the prey (``prey_mode="agent"``) and the pursuers are the
team ``--pursuers`` names (a policy name such as ``cooperative``, or a trained pursuers' run
folder), through ``hunting_env.envs.vec_env.HuntingVecEnv(learner="prey")``; the hyperparameters
come from ``hyperparams/<algo>_prey.yml`` and the run is written to
``<out>/<scenario>/<algo>_prey_s<seed>``. Its success rate is the prey's: the fraction of episodes
that end without a capture.
"""

from __future__ import annotations

import dataclasses
import json
import platform
import time
from pathlib import Path
from typing import Any

import stable_baselines3 as sb3
import torch
from stable_baselines3.common.vec_env import VecEnvWrapper, VecMonitor, VecNormalize

from hunting_env import HuntingConfig
from hunting_env.baselines.registry import refuse_unplayed_members
from hunting_env.envs.vec_env import HuntingVecEnv
from hunting_env.observe.observation import obs_fields
from hunting_env.training.backends.sb3.algorithms import algorithm_class
from hunting_env.training.backends.sb3.callbacks import (
    AtomicCheckpoints,
    TimedEvalCallback,
    ToleranceCurriculumCallback,
)
from hunting_env.training.recipes.arguments import VALIDATION_SEED, Args, run_dir
from hunting_env.training.recipes.curriculum import ToleranceCurriculum, tolerances_of
from hunting_env.training.recipes.hyperparams import (
    HYPERPARAMS_DIR,
    HyperparamError,
    algo_kwargs_for_sb3,
    announce_rounding,
    load_hyperparams,
    mixture_configs,
    policy_kwargs,
    split,
    validation_configs,
    whole_rollouts,
    with_changes,
)
from hunting_env.training.recipes.imitate import CloneSettings, clone_into
from hunting_env.training.recipes.starting_points import last_checkpoint, start_from
from hunting_env.training.runs.atomic import save_with, write_text
from hunting_env.training.runs.resolve import prey_policy, team_policy


class FixedSeedReset(VecEnvWrapper):
    """Makes every ``reset()`` of an SB3 VecEnv start from the same seeds, so that periodic
    evaluations are played on the same episodes."""

    def __init__(self, venv, seed: int) -> None:
        super().__init__(venv)
        self.fixed_seed = seed

    def reset(self):
        """Reseed, then reset."""
        self.venv.seed(self.fixed_seed)
        return self.venv.reset()

    def step_wait(self):
        """Pass the step through."""
        return self.venv.step_wait()


def make_vec_env(
    config,
    episodes: int,
    normalize: dict[str, Any],
    eval_seed: int | None = None,
    prey_against: str | None = None,
    prey: str | None = None,
):
    """``HuntingVecEnv`` of one config or a list of them (against ``prey``, a prey policy, if
    given; or, with ``prey_against`` naming a pursuer team, the prey as the learner), in
    ``VecMonitor`` and ``VecNormalize``."""
    configs = list(config) if isinstance(config, (list, tuple)) else [config]
    tasks = [c.replace(prey_mode="agent") for c in configs]  # as the opponents meet the prey
    if prey_against is None:
        preys = None if prey is None else [prey_policy(prey, task) for task in tasks]
        venv = HuntingVecEnv(configs, num_episodes=episodes, prey=preys)
    else:
        teams = [team_policy(prey_against, task) for task in tasks]
        venv = HuntingVecEnv(configs, num_episodes=episodes, learner="prey", pursuers=teams)
    if eval_seed is None:  # validation may sample a pool; training must meet all of it
        refuse_unplayed_members(venv.preys or venv.pursuers or [], episodes)
    venv = VecMonitor(venv)
    if eval_seed is not None:
        venv = FixedSeedReset(venv, eval_seed)
        return VecNormalize(
            venv, training=False, norm_obs=normalize.get("norm_obs", True), norm_reward=False
        )
    return VecNormalize(venv, **normalize)


def stage_ends(stages: list[int], total: int) -> list[int]:
    """The agent-step counts at which the stages of a run end: the ``stages`` of the
    hyperparameter file below ``total``, then ``total``."""
    return sorted({end for end in stages if end < total} | {total})


def build_model(args: Args, run: dict, algo_kwargs: dict, env, out: Path):
    """``(model, env, resumed)``: the run's model, new (or started from ``--init``) or loaded
    from its last checkpoint for ``--resume`` (with its normalisation statistics, ``env``
    then being the one that carries them), and that checkpoint's paths (``None`` if new)."""
    algo_class = algorithm_class(args.algo)
    resumed = last_checkpoint(out) if args.resume else None
    if args.resume and resumed is None:
        raise ValueError(f"--resume: no checkpoint in {out / 'checkpoints'}")
    if resumed is not None:
        model_path, stats_path = resumed
        if stats_path is not None:
            env = VecNormalize.load(str(stats_path), env.venv)
        model = algo_class.load(model_path, env=env, device="cpu", tensorboard_log=str(out / "tb"))
        print(f"resuming from {model_path} at {model.num_timesteps} agent-steps")
    else:
        try:
            model = algo_class(
                run.get("policy", "MlpPolicy"),
                env,
                seed=args.seed,
                device="cpu",
                tensorboard_log=str(out / "tb"),
                policy_kwargs=policy_kwargs(run["policy_kwargs"]),
                **algo_kwargs_for_sb3(algo_kwargs),
            )
        except TypeError as exc:
            raise HyperparamError(f"a hyperparameter is not one of {args.algo}'s: {exc}") from None
        if args.init:
            start_from(model, Path(args.init), args.side)
            print(f"starting from the policy of {args.init}")

    return model, env, resumed


def clone_start(args: Args, run: dict, model, env, configs: list, resumed) -> dict | None:
    """Clone the recipe's scripted team into a fresh model (``imitate.py``); the record of the
    cloning, or ``None`` for a recipe without ``clone`` or a run that resumes."""
    settings = CloneSettings.from_hyperparams(run.get("clone"), "the recipe's")
    if settings is None or resumed is not None:
        return None
    print(f"cloning {settings.policy} into the first policy ({settings.rounds} DAgger rounds)")
    record = clone_into(model, env, configs, settings, args.seed)
    print(f"cloned in {record['seconds']:.0f} s: {record['rounds_fitted'][-1]}")
    return record


def check_clone(args: Args, run: dict) -> None:
    """A ``ValueError`` if the recipe's ``clone`` cannot start this run: it starts a PPO team
    that no ``--init`` starts already."""
    if run.get("clone") is None:
        return
    if args.algo != "ppo" or args.side != "pursuers":
        raise HyperparamError(
            f"the recipe's clone starts a PPO team; this run trains the {args.side} with "
            f"{args.algo} (allowed: --algo ppo, the pursuers' side)"
        )
    if args.init:
        raise ValueError(
            f"--init {args.init} and the recipe's clone both give the first policy: drop one"
        )


def training_callbacks(
    args: Args, run, algo_kwargs, config, eval_env, out, total, previous, model, resumed
) -> list:
    """The run's callbacks: validation with its wall-clock and atomic checkpoints, and the
    tolerance curriculum where the hyperparameter file has one."""
    per_call = model.n_envs
    eval_freq = args.eval_freq or max(total // 20, 1)
    # No more often than once a rollout: a short run must not evaluate or save at every step.
    rollout_calls = int(algo_kwargs.get("n_steps", 1))
    scenario_names = run["validation"] or [args.scenario]
    callbacks = [
        TimedEvalCallback(
            eval_env,
            # each slot's scenario, so that the log keeps a success rate per scenario
            slot_scenarios=[scenario_names[k] for k in eval_env.get_attr("config_index")],
            clock_offset=float(previous.get("train_seconds", 0.0)),
            n_eval_episodes=eval_env.num_envs,
            eval_freq=max(eval_freq // per_call, rollout_calls),
            log_path=str(out / "eval"),
            best_model_save_path=str(out / "best"),
            deterministic=True,
            verbose=0,
        ),
        AtomicCheckpoints(
            save_freq=max(total // max(args.checkpoints, 1) // per_call, rollout_calls),
            save_path=str(out / "checkpoints"),
            save_vecnormalize=True,
        ),
    ]
    curriculum = ToleranceCurriculum.from_hyperparams(run.get("tolerance_curriculum"), "run")
    if curriculum is not None:
        callbacks.append(ToleranceCurriculumCallback(curriculum, tolerances_of(config)))
    if resumed is not None:
        callbacks[0].continue_log(model.num_timesteps)
    return callbacks


def save_run(
    model, env, out, args, config, params, train_configs, seconds, total_seconds, start_steps,
    cloned=None,
):  # fmt: skip
    """Write the trained model, its normalisation statistics, a last checkpoint and
    ``run.json``; returns the record."""
    save_with(model.save, out / "model.zip")
    save_with(env.save, out / "vecnormalize.pkl")
    # a checkpoint at the end too, so that --resume (and self-play's next round) goes on from it
    steps = model.num_timesteps
    save_with(model.save, out / "checkpoints" / f"rl_model_{steps}_steps.zip")
    save_with(env.save, out / "checkpoints" / f"rl_model_vecnormalize_{steps}_steps.pkl")
    record = {
        "args": dataclasses.asdict(args),
        "config": dataclasses.asdict(config),
        "observation_fields": list(obs_fields(config)) if args.side == "pursuers" else None,
        "hyperparams": params,
        "timesteps": int(model.num_timesteps),
        "train_configs": train_configs,
        "clone": cloned,
        "train_seconds": total_seconds,
        "agent_steps_per_s": (model.num_timesteps - start_steps) / seconds,
        "machine": f"{platform.machine()}, Python {platform.python_version()}, "
        f"torch {torch.__version__}, stable-baselines3 {sb3.__version__}, threads {args.threads}",
    }
    write_text(out / "run.json", json.dumps(record, indent=2, default=str))
    return record


def train(args: Args) -> Path:
    """Train (or resume) one run and write its folder; returns the folder."""
    prey = args.side == "prey"
    default_file = HYPERPARAMS_DIR / f"{args.algo}_prey.yml" if prey else None
    params = load_hyperparams(args.algo, args.recipe_section, args.hyperparams or default_file)
    params = with_changes(params, args.changes)
    run, algo_kwargs = split(params)
    env_kwargs = {**run["env_kwargs"], **({"prey_mode": "agent"} if prey else {})}
    config = HuntingConfig.from_scenario(args.scenario, **env_kwargs)
    train_configs = mixture_configs(config, run["mixture"])
    validation = validation_configs(run["validation"], env_kwargs) or [config]
    against = args.pursuers if prey else None
    check_clone(args, run)
    total = args.timesteps or run["n_timesteps"]
    torch.set_num_threads(args.threads)

    out = run_dir(args)
    env = make_vec_env(
        train_configs, run["n_envs"], run["normalize"], prey_against=against, prey=args.prey or None
    )
    # a task whose prey is an agent (a learned prey's task) is validated against that prey
    agent_prey = not prey and env_kwargs.get("prey_mode") == "agent"
    eval_env = make_vec_env(
        validation,
        args.eval_episodes,
        run["normalize"],
        eval_seed=VALIDATION_SEED,
        prey_against=against,
        prey=args.prey or None if agent_prey else None,
    )
    model, env, resumed = build_model(args, run, algo_kwargs, env, out)

    # everything is checked: now the run's folder may be made
    out.mkdir(parents=True, exist_ok=True)
    per_call = env.num_envs
    rollout = per_call * int(algo_kwargs.get("n_steps", 1))
    requested, total = total, whole_rollouts(total, rollout, model.num_timesteps)
    announce_rounding(requested, total, rollout)
    record_path = out / "run.json"
    previous = (
        json.loads(record_path.read_text()) if resumed is not None and record_path.is_file() else {}
    )
    cloned = clone_start(args, run, model, env, train_configs, resumed) or previous.get("clone")
    callbacks = training_callbacks(
        args, run, algo_kwargs, config, eval_env, out, total, previous, model, resumed
    )
    start, start_steps = time.perf_counter(), model.num_timesteps
    ends = {whole_rollouts(end, rollout, start_steps) for end in stage_ends(run["stages"], total)}
    for stage_end in sorted(ends):
        if model.num_timesteps >= stage_end:
            continue
        # Each stage runs the learning-rate schedule over the horizon up to its own end, from
        # where the last one stopped: what `--resume --timesteps <end>` does after a run.
        model.learn(
            total_timesteps=stage_end - model.num_timesteps,
            callback=callbacks,
            progress_bar=args.progress_bar,
            reset_num_timesteps=model.num_timesteps == 0 and resumed is None,
        )
    seconds = time.perf_counter() - start
    total_seconds = seconds + float(previous.get("train_seconds", 0.0))

    record = save_run(
        model, env, out, args, config, params, len(train_configs), seconds, total_seconds,
        start_steps, cloned,
    )  # fmt: skip
    print(
        f"trained {model.num_timesteps - start_steps} agent-steps in {seconds:.0f} s "
        f"({record['agent_steps_per_s']:,.0f}/s); wrote {out}"
    )
    return out
