"""hunting-env as a BenchMARL task, so that BenchMARL's algorithms run on it unchanged.

    python -m hunting_env.training.backends.benchmarl.task --algo mappo --frames 2000000 --seed 0
    python -m hunting_env.training.backends.benchmarl.task --algo masac maddpg --frames 600 --quick

BenchMARL 1.5.2 resolves only with torchrl 0.11.1 and tensordict 0.11.0, so it lives in a
virtual environment of its own (docs/marl.md, "BenchMARL"). The task is
:class:`HuntingTask`, one member per randomised scenario; ``HuntingTask.MIXED.get_task(config)``
takes ``HuntingConfig`` fields, and ``reward_scale`` (a factor on the pursuers' rewards, TorchRL's
``RewardScaling``; ``--reward-scale``). Its environment is the native batched
``hunting_env.envs.torchrl_env.HuntingTorchRLEnv`` (BenchMARL's ``num_envs`` episodes in one batch),
with the pursuers as the group ``pursuer`` and the global ``state`` for centralised critics.

A BenchMARL "frame" is one step of one episode (``n`` agent-steps). After training, the command
plays the trained policy, deterministically, on the evaluation suite's scenarios and seeds
(those of ``hunting-env evaluate``) and writes the success and the hold of every episode to
``<out>/<algo>_s<seed>/suite.npz`` (``<out>/reward_scaled/...`` with ``--reward-scale``), beside
BenchMARL's own output; in the main environment,
``python -m hunting_env.training.evaluation.benchmarl_runs <out>`` tabulates them as ``hunting-env
evaluate`` does (interquartile mean over seeds with rliable's interval).
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import json
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from benchmarl.environments.common import Task, TaskClass
from torchrl.data import Composite
from torchrl.envs import EnvBase

from hunting_env import HuntingConfig
from hunting_env.envs.torchrl_env import PURSUER_GROUP, HuntingTorchRLEnv
from hunting_env.observe.observation import obs_dim
from hunting_env.paper.episodes import play
from hunting_env.training.backends.benchmarl.experiment import (
    ON_POLICY,
    Settings,
    ToleranceCurriculumCallback,
    algorithm_config,
    batched_policy,
    experiment_config,
    export_actor,
    model_config,
)
from hunting_env.training.recipes.curriculum import ToleranceCurriculum
from hunting_env.training.runs.atomic import write_text
from hunting_env.training.runs.record import playable_record

TASK_DEFAULTS: dict[str, Any] = {
    "n_pursuers": 3,
    "obs_version": 1,
    "terminate_on_capture": True,
}
"""The task's config unless given: three pursuers, ``Hunting-v2``'s observation and reward
(``reward_version=2``, ``HuntingConfig``'s default), capture ending the episode."""
SUITE_SCENARIOS = ("straight", "reactive", "reactive_noisy", "random", "fast_prey")
"""The evaluation suite's randomised scenarios at the task's team size."""
EVAL_SEED = 1_000_000
ALGORITHMS = ("mappo", "ippo", "masac", "maddpg")


class HuntingClass(TaskClass):
    """How BenchMARL builds a hunting-env task: a scenario name and ``HuntingConfig`` fields."""

    def get_env_fun(self, num_envs: int, continuous_actions: bool, seed: int | None, device: Any):
        config = {**TASK_DEFAULTS, **copy.deepcopy(self.config)}
        config.pop("reward_scale", None)  # the task's, not the environment's (below)
        scenario = self.name.lower()
        return lambda: HuntingTorchRLEnv(
            scenario=scenario, num_envs=num_envs, seed=seed, device=device, **config
        )

    def get_env_transforms(self, env: EnvBase) -> list:
        """With ``reward_scale`` in the task's config, the pursuers' rewards times it (TorchRL's
        ``RewardScaling``): the environment's rewards are a few units per step, and returns of
        thousands, which a critic regressing them unscaled fits slowly."""
        scale = self.config.get("reward_scale")
        if scale is None:
            return []
        from torchrl.envs.transforms import RewardScaling

        return [RewardScaling(loc=0.0, scale=float(scale), in_keys=[(PURSUER_GROUP, "reward")])]

    def supports_continuous_actions(self) -> bool:
        return True

    def supports_discrete_actions(self) -> bool:
        return False

    def has_render(self, env: EnvBase) -> bool:
        return False

    def max_steps(self, env: EnvBase) -> int:
        return env.config.max_cycles

    def group_map(self, env: EnvBase) -> dict[str, list[str]]:
        return env.group_map

    def observation_spec(self, env: EnvBase) -> Composite:
        spec = env.full_observation_spec_unbatched.clone()
        for key in ("state", "is_success"):  # not an observation of any agent
            del spec[key]
        return spec

    def info_spec(self, env: EnvBase) -> Composite | None:
        return None

    def state_spec(self, env: EnvBase) -> Composite | None:
        return Composite({"state": env.full_observation_spec_unbatched["state"].clone()})

    def action_spec(self, env: EnvBase) -> Composite:
        return env.full_action_spec_unbatched

    def action_mask_spec(self, env: EnvBase) -> Composite | None:
        return None

    @staticmethod
    def env_name() -> str:
        return "hunting"

    @staticmethod
    def log_info(batch) -> dict[str, float]:
        """The capture rate of the episodes that ended in the batch."""
        done = batch.get(("next", "done"))
        if not done.any():
            return {}
        captured = batch.get(("next", "terminated"))[done]
        return {"collection/capture_rate": float(captured.float().mean())}


class HuntingTask(Task):
    """hunting-env's randomised scenarios as BenchMARL tasks."""

    MIXED = None
    STRAIGHT = None
    REACTIVE = None
    REACTIVE_NOISY = None
    RANDOM = None
    FAST_PREY = None

    @staticmethod
    def associated_class():
        return HuntingClass


def play_suite(act, config: dict[str, Any], episodes: int) -> dict[str, np.ndarray]:
    """Every ``EpisodeScores`` field of every episode of the suite's scenarios, as
    ``hunting-env evaluate`` plays them (its seeds and its hold window), keyed
    ``<scenario>/<field>`` (``evaluation/benchmarl_runs.py`` reads them back)."""
    results = {}
    for name in SUITE_SCENARIOS:
        cfg = HuntingConfig.from_scenario(name, **config)
        scores = play(cfg, act, episodes, seed=EVAL_SEED)
        for field, values in dataclasses.asdict(scores).items():
            results[f"{name}/{field}"] = values
    return results


def run(
    algo: str, seed: int, frames: int, out: Path, episodes: int, quick: bool, settings: Settings
) -> Path:
    """Train one BenchMARL experiment on ``HuntingTask.MIXED``, export its actor (``model.pt``,
    ``backends/benchmarl/policy.py``) and play the suite; the run's record is ``run.json``."""
    from benchmarl.experiment import Experiment

    folder = out / f"{algo}_s{seed}"
    folder.mkdir(parents=True, exist_ok=True)
    on_policy = algo in ON_POLICY
    task_config = {} if settings.reward_scale is None else {"reward_scale": settings.reward_scale}
    n = TASK_DEFAULTS["n_pursuers"]
    callbacks = [] if settings.curriculum is None else [
        ToleranceCurriculumCallback(settings.curriculum, n)
    ]  # fmt: skip
    model = model_config(settings.recipe)
    experiment = Experiment(
        task=HuntingTask.MIXED.get_task(config=task_config),
        algorithm_config=algorithm_config(algo, settings),
        model_config=model,
        critic_model_config=model_config(settings.recipe),
        seed=seed,
        config=experiment_config(frames, folder, quick, on_policy, settings.recipe and on_policy),
        callbacks=callbacks,
    )
    start = time.perf_counter()
    experiment.run()
    seconds = time.perf_counter() - start
    cfg = HuntingConfig.from_scenario("mixed", **TASK_DEFAULTS)
    squash = "clip" if settings.tanh_normal is False else "tanh"
    network = export_actor(experiment.policy, model, obs_dim(cfg), folder / "model.pt", squash)
    suite = play_suite(batched_policy(experiment.policy), TASK_DEFAULTS, episodes)
    np.savez(folder / "suite.npz", **suite)
    record = {
        "algo": algo,
        "seed": seed,
        "frames": experiment.total_frames,
        "agent_steps": experiment.total_frames * n,
        "train_seconds": seconds,
        "task": {"scenario": "mixed", **TASK_DEFAULTS},
        **settings.record(),
        "success": {name: float(suite[f"{name}/success"].mean()) for name in SUITE_SCENARIOS},
        # what playing the exported actor needs (hunting_env.training.runs.record)
        **playable_record(cfg, algo, seed, "mixed", "benchmarl"),
        "network": network,
    }
    write_text(folder / "run.json", json.dumps(record, indent=2))
    print(json.dumps(record))
    return folder


def settings_from_args(args: argparse.Namespace) -> Settings:
    """The run's :class:`Settings` from the command line."""
    flag = "--tolerance-curriculum"
    curriculum = ToleranceCurriculum.from_option(args.tolerance_curriculum, flag)
    return Settings(
        recipe=args.recipe,
        reward_scale=args.reward_scale,
        entropy_coef=args.entropy_coef,
        lmbda=args.lmbda,
        scale_mapping=args.scale_mapping,
        tanh_normal=args.tanh_normal,
        curriculum=curriculum,
        normalize_advantage=args.normalize_advantage,
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m hunting_env.training.backends.benchmarl.task",
        description=__doc__.split("\n")[0],
    )
    parser.add_argument("--algo", nargs="+", choices=ALGORITHMS, default=["mappo"])
    parser.add_argument("--seed", type=int, nargs="+", default=[0])
    parser.add_argument("--frames", type=int, default=3_000_000, help="BenchMARL frames")
    parser.add_argument("--episodes", type=int, default=100, help="suite episodes per scenario")
    parser.add_argument("--out", default="runs/benchmarl")
    parser.add_argument("--quick", action="store_true", help="tiny batches (the CI check)")
    parser.add_argument(
        "--recipe",
        action="store_true",
        help="the batch shapes, learning rate and network of hyperparams/mappo.yml",
    )
    parser.add_argument(
        "--reward-scale", type=float, default=None, help="the task's reward_scale (none: 1)"
    )
    parser.add_argument(
        "--entropy-coef", type=float, default=None, help="MAPPO/IPPO entropy bonus (none: 0)"
    )
    parser.add_argument(
        "--lmbda", type=float, default=None, help="MAPPO/IPPO GAE lambda (none: 0.9)"
    )
    parser.add_argument(
        "--tanh-normal",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="MAPPO/IPPO actor: a tanh-squashed Gaussian, or (--no-tanh-normal) a Gaussian whose "
        "actions the environment clips (none: BenchMARL's, tanh)",
    )
    parser.add_argument(
        "--scale-mapping",
        default=None,
        help="MAPPO/IPPO actor's scale mapping, e.g. biased_softplus_0.5 (none: "
        "biased_softplus_1.0, an initial scale of 1)",
    )
    parser.add_argument(
        "--normalize-advantage",
        action="store_true",
        help="MAPPO/IPPO: standardise each minibatch's advantages, as mappo.yml does (BenchMARL "
        "hard-codes no normalisation; the algorithm is otherwise BenchMARL's)",
    )
    parser.add_argument(
        "--tolerance-curriculum",
        nargs=2,
        metavar=("FACTOR", "UNTIL"),
        default=None,
        help="capture tolerances FACTOR times the task's at first, the task's from agent-step "
        "UNTIL on (mappo.yml: 3 10000000; none: the task's throughout)",
    )
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.reward_scale is not None and not args.reward_scale > 0:
        parser.error(f"--reward-scale {args.reward_scale}: allowed a number > 0")
    if args.entropy_coef is not None and not args.entropy_coef >= 0:
        parser.error(f"--entropy-coef {args.entropy_coef}: allowed a number >= 0")
    if args.lmbda is not None and not 0 <= args.lmbda <= 1:
        parser.error(f"--lmbda {args.lmbda}: allowed a number in [0, 1]")
    if args.normalize_advantage and not set(args.algo) <= set(ON_POLICY):
        parser.error(f"--normalize-advantage: allowed with --algo {' or '.join(ON_POLICY)} only")
    if args.frames < 1 or args.episodes < 1 or min(args.seed) < 0:
        parser.error("--frames and --episodes must be >= 1, --seed >= 0")
    if args.scale_mapping is not None:
        from tensordict.nn.utils import mappings

        try:
            mappings(args.scale_mapping)
        except (KeyError, NotImplementedError, ValueError):
            parser.error(
                f"--scale-mapping {args.scale_mapping!r}: allowed biased_softplus_<scale>, "
                "softplus, exp, relu, biased_softplus"
            )
    try:
        settings = settings_from_args(args)
    except ValueError as exc:
        parser.error(str(exc))
    torch.set_num_threads(1)
    for algo in args.algo:
        for seed in args.seed:
            folder = Path(args.out) / ("" if args.reward_scale is None else "reward_scaled")
            run(algo, seed, args.frames, folder, args.episodes, args.quick, settings)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
