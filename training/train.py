"""Train pursuers with Stable-Baselines3 on a named scenario.

    python -m training.train --algo ppo --scenario reactive --seed 0
    python -m training.train --algo sac --scenario straight --timesteps 200000

One shared policy acts for every pursuer (parameter sharing) through ``HuntingVecEnv``, the
batched core as an SB3 ``VecEnv``. Hyperparameters come from ``training/hyperparams/<algo>.yml``
(RL Zoo's layout). A run writes, under ``<out>/<scenario>/<algo>_s<seed>/``: ``model.zip``,
``vecnormalize.pkl`` (observation and reward statistics), ``run.json`` (everything needed to
rebuild and reload the run: task, hyperparameters, seed, versions, time and steps), periodic
``checkpoints/``, ``eval/evaluations.npz`` with success rates, ``best/`` and TensorBoard logs in
``tb/``. The same seed gives the same run.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import platform
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import stable_baselines3 as sb3
import torch
from stable_baselines3.common.callbacks import CheckpointCallback, EvalCallback
from stable_baselines3.common.vec_env import VecEnvWrapper, VecMonitor, VecNormalize

from hunting_env import HuntingConfig
from hunting_env.vec_env import HuntingVecEnv
from training.atomic import save_with, write_text
from training.hyperparams import HyperparamError, load_hyperparams, policy_kwargs, split

EVAL_SEED = 1_000_000
"""Evaluation episodes are seeded from here on: disjoint from training seeds (< EVAL_SEED)."""


@dataclass
class Args:
    algo: str = "ppo"
    """Algorithm: ppo or sac."""
    scenario: str = "mixed"
    """Scenario name (hunting_env.HuntingConfig.from_scenario)."""
    seed: int = 0
    """Seed of the run (model, environments, sampling); below 1,000,000."""
    timesteps: int = 0
    """Agent-steps to train for; 0 takes n_timesteps from the hyperparameter file."""
    hyperparams: str = ""
    """Hyperparameter file; empty for training/hyperparams/<algo>.yml."""
    out: str = "runs/train"
    """Root folder of the runs."""
    eval_freq: int = 0
    """Agent-steps between evaluations; 0 for a tenth of the run."""
    eval_episodes: int = 16
    """Episodes per periodic evaluation."""
    checkpoints: int = 5
    """How many checkpoints to keep over the run."""
    progress_bar: bool = True
    """Show a progress bar (tqdm and rich)."""
    threads: int = 1
    """Torch threads."""
    resume: bool = False
    """Continue the run in the output folder from its last checkpoint, up to --timesteps."""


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


class AtomicCheckpoints(CheckpointCallback):
    """SB3's checkpoints (model and normalisation statistics), each written whole or not at all."""

    def _on_step(self) -> bool:
        if self.n_calls % self.save_freq == 0:
            model_path = self._checkpoint_path(extension="zip")
            save_with(self.model.save, model_path)
            env = self.model.get_vec_normalize_env()
            if self.save_vecnormalize and env is not None:
                save_with(env.save, self._checkpoint_path("vecnormalize_", extension="pkl"))
        return True


def last_checkpoint(run: Path) -> tuple[Path, Path | None] | None:
    """The newest checkpoint of a run folder (model, statistics), or ``None``."""
    models = sorted(
        (run / "checkpoints").glob("rl_model_*_steps.zip"),
        key=lambda p: int(p.stem.split("_")[-2]),
    )
    if not models:
        return None
    steps = models[-1].stem.split("_")[-2]
    stats = run / "checkpoints" / f"rl_model_vecnormalize_{steps}_steps.pkl"
    return models[-1], stats if stats.is_file() else None


def make_vec_env(config, episodes: int, normalize: dict[str, Any], eval_seed: int | None = None):
    """``HuntingVecEnv`` wrapped in ``VecMonitor`` and ``VecNormalize``."""
    venv = VecMonitor(HuntingVecEnv(config, num_episodes=episodes))
    if eval_seed is not None:
        venv = FixedSeedReset(venv, eval_seed)
        return VecNormalize(
            venv, training=False, norm_obs=normalize.get("norm_obs", True), norm_reward=False
        )
    return VecNormalize(venv, **normalize)


def run_dir(args: Args) -> Path:
    """``<out>/<scenario>/<algo>_s<seed>``: where a run writes."""
    return Path(args.out) / args.scenario / f"{args.algo}_s{args.seed}"


def train(args: Args) -> Path:
    """Train (or resume) one run and write its folder; returns the folder."""
    params = load_hyperparams(args.algo, args.scenario, args.hyperparams or None)
    run, algo_kwargs = split(params)
    config = HuntingConfig.from_scenario(args.scenario, **run["env_kwargs"])
    total = args.timesteps or run["n_timesteps"]
    torch.set_num_threads(args.threads)

    out = run_dir(args)
    out.mkdir(parents=True, exist_ok=True)
    env = make_vec_env(config, run["n_envs"], run["normalize"])
    eval_env = make_vec_env(config, args.eval_episodes, run["normalize"], eval_seed=EVAL_SEED)
    algo_class = {"ppo": sb3.PPO, "sac": sb3.SAC}[args.algo]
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
                **algo_kwargs,
            )
        except TypeError as exc:
            raise HyperparamError(f"a hyperparameter is not one of {args.algo}'s: {exc}") from None

    eval_freq = args.eval_freq or max(total // 10, 1)
    per_call = env.num_envs
    callbacks = [
        EvalCallback(
            eval_env,
            n_eval_episodes=args.eval_episodes * config.n_pursuers,
            eval_freq=max(eval_freq // per_call, 1),
            log_path=str(out / "eval"),
            best_model_save_path=str(out / "best"),
            deterministic=True,
            verbose=0,
        ),
        AtomicCheckpoints(
            save_freq=max(total // max(args.checkpoints, 1) // per_call, 1),
            save_path=str(out / "checkpoints"),
            save_vecnormalize=True,
        ),
    ]
    start, start_steps = time.perf_counter(), model.num_timesteps
    remaining = max(total - model.num_timesteps, 0)
    model.learn(
        total_timesteps=remaining,
        callback=callbacks,
        progress_bar=args.progress_bar,
        reset_num_timesteps=resumed is None,
    )
    seconds = time.perf_counter() - start

    save_with(model.save, out / "model.zip")
    save_with(env.save, out / "vecnormalize.pkl")
    record = {
        "args": dataclasses.asdict(args),
        "config": dataclasses.asdict(config),
        "hyperparams": params,
        "timesteps": int(model.num_timesteps),
        "train_seconds": seconds,
        "agent_steps_per_s": (model.num_timesteps - start_steps) / seconds,
        "machine": f"{platform.machine()}, Python {platform.python_version()}, "
        f"torch {torch.__version__}, stable-baselines3 {sb3.__version__}, threads {args.threads}",
    }
    write_text(out / "run.json", json.dumps(record, indent=2, default=str))
    print(
        f"trained {model.num_timesteps - start_steps} agent-steps in {seconds:.0f} s "
        f"({record['agent_steps_per_s']:,.0f}/s); wrote {out}"
    )
    return out


def parse_args(argv: list[str] | None = None) -> Args:
    """``Args`` from the command line, checked."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    for field in dataclasses.fields(Args):
        flag = f"--{field.name.replace('_', '-')}"
        if field.type in ("bool", bool):
            parser.add_argument(flag, action=argparse.BooleanOptionalAction, default=field.default)
        else:
            kind = int if field.type in ("int", int) else str
            parser.add_argument(flag, type=kind, default=field.default)
    args = Args(**vars(parser.parse_args(argv)))
    if args.algo not in ("ppo", "sac"):
        parser.error(f"--algo {args.algo!r}: allowed ppo, sac")
    if not 0 <= args.seed < EVAL_SEED:
        parser.error(f"--seed {args.seed}: allowed 0 <= seed < {EVAL_SEED}")
    if args.timesteps < 0 or args.eval_freq < 0 or args.eval_episodes < 1 or args.threads < 1:
        parser.error("--timesteps and --eval-freq must be >= 0, --eval-episodes and --threads >= 1")
    return args


def main(argv: list[str] | None = None) -> int:
    """Command line: train; 2 on a user mistake (unknown scenario, bad hyperparameters)."""
    args = parse_args(argv)
    try:
        train(args)
    except ValueError as exc:  # HyperparamError, an unknown scenario, an invalid config field
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
