"""hunting-env as a BenchMARL task, so that BenchMARL's algorithms run on it unchanged.

    python -m hunting_env.training.benchmarl_task --algo mappo --frames 2000000 --seed 0
    python -m hunting_env.training.benchmarl_task --algo masac maddpg --frames 600 --quick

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
``python -m hunting_env.training.benchmarl_summary <out>`` tabulates them as ``hunting-env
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
from hunting_env.paper.episodes import play

TASK_DEFAULTS: dict[str, Any] = {
    "n_pursuers": 3,
    "obs_version": 1,
    "terminate_on_capture": True,
    "capture_bonus": 100.0,
}
"""The task's config unless given: the team size and the rewards of the TorchRL recipes
(``hunting_env/training/hyperparams/mappo.yml``)."""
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


def algorithm_config(name: str):
    """BenchMARL's own configuration of an algorithm (its YAML defaults)."""
    from benchmarl.algorithms import IppoConfig, MaddpgConfig, MappoConfig, MasacConfig

    configs = {"mappo": MappoConfig, "ippo": IppoConfig, "masac": MasacConfig}
    configs["maddpg"] = MaddpgConfig
    return configs[name].get_from_yaml()


def experiment_config(frames: int, out: Path, quick: bool, on_policy: bool, recipe: bool):
    """BenchMARL's default experiment, on the CPU, with a budget of ``frames`` and the CSV
    logger; ``recipe`` gives the on-policy algorithms the batch shapes of ``mappo.yml``
    (:func:`recipe_settings`); ``quick`` shrinks the batches so that an experiment of a few
    hundred frames runs."""
    from benchmarl.experiment import ExperimentConfig

    config = ExperimentConfig.get_from_yaml()
    if recipe:
        recipe_settings(config)
    config.max_n_frames = frames
    config.loggers = ["csv"]
    config.render = False
    config.save_folder = str(out)
    config.checkpoint_at_end = True
    # about ten evaluations; BenchMARL wants a multiple of the frames collected per batch
    per_batch = config.collected_frames_per_batch(on_policy)
    config.evaluation_interval = max(frames // 10 // per_batch, 1) * per_batch
    if quick:
        config.on_policy_collected_frames_per_batch = 100
        config.on_policy_n_envs_per_worker = 2
        config.on_policy_minibatch_size = 50
        config.on_policy_n_minibatch_iters = 2
        config.off_policy_collected_frames_per_batch = 100
        config.off_policy_n_envs_per_worker = 2
        config.off_policy_n_optimizer_steps = 2
        config.off_policy_train_batch_size = 32
        config.off_policy_memory_size = 1000
        config.evaluation_episodes = 2
        config.evaluation_interval = 200
    return config


def recipe_settings(config) -> None:
    """The experiment settings of ``hunting_env/training/hyperparams/mappo.yml`` in BenchMARL's
    terms (a frame is one step of one episode, three agent-steps): 96 episodes x 256 steps per batch
    (73,728 agent-steps), minibatches of 1,365 frames (4,096 agent-steps), 5 passes over the
    batch, learning rate 3e-4. BenchMARL's defaults (6,000 frames per batch, 45 passes of 400)
    take about 29 s per batch on one core of the development machine, 675 updates per 18,000
    agent-steps, which no budget of this machine could carry to tens of millions of steps."""
    config.lr = 3e-4
    config.on_policy_collected_frames_per_batch = 96 * 256
    config.on_policy_n_envs_per_worker = 96
    config.on_policy_minibatch_size = 1365
    config.on_policy_n_minibatch_iters = 5


def model_config(recipe: bool):
    """BenchMARL's MLP (its defaults: 256 x 256, tanh), or ``mappo.yml``'s 64 x 64 (tanh)."""
    from benchmarl.models.mlp import MlpConfig

    model = MlpConfig.get_from_yaml()
    if recipe:
        model.num_cells = [64, 64]
        model.activation_class = torch.nn.Tanh
    return model


def batched_policy(policy):
    """A BenchMARL policy as a batched policy: observations ``(B, n, d)`` to actions."""
    from tensordict import TensorDict
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    def act(obs: np.ndarray) -> np.ndarray:
        obs = torch.as_tensor(np.array(obs, dtype=np.float32))  # a copy: obs may be read-only
        td = TensorDict({PURSUER_GROUP: {"observation": obs}}, batch_size=obs.shape[:1])
        with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
            actions = policy(td).get((PURSUER_GROUP, "action"))
        return actions.clamp(-1.0, 1.0).numpy()

    return act


def play_suite(act, config: dict[str, Any], episodes: int) -> dict[str, np.ndarray]:
    """Every ``EpisodeScores`` field of every episode of the suite's scenarios, as
    ``hunting-env evaluate`` plays them (its seeds and its hold window), keyed
    ``<scenario>/<field>`` (``benchmarl_summary.py`` reads them back)."""
    results = {}
    for name in SUITE_SCENARIOS:
        cfg = HuntingConfig.from_scenario(name, **config)
        scores = play(cfg, act, episodes, seed=EVAL_SEED)
        for field, values in dataclasses.asdict(scores).items():
            results[f"{name}/{field}"] = values
    return results


def run(
    algo: str,
    seed: int,
    frames: int,
    out: Path,
    episodes: int,
    quick: bool,
    recipe: bool,
    reward_scale: float | None = None,
) -> Path:
    """Train one BenchMARL experiment on ``HuntingTask.MIXED`` and play the suite."""
    from benchmarl.experiment import Experiment

    folder = out / f"{algo}_s{seed}"
    folder.mkdir(parents=True, exist_ok=True)
    on_policy = algo in ("mappo", "ippo")
    task = HuntingTask.MIXED.get_task(
        config={} if reward_scale is None else {"reward_scale": reward_scale}
    )
    experiment = Experiment(
        task=task,
        algorithm_config=algorithm_config(algo),
        model_config=model_config(recipe),
        critic_model_config=model_config(recipe),
        seed=seed,
        config=experiment_config(frames, folder, quick, on_policy, recipe and on_policy),
    )
    start = time.perf_counter()
    experiment.run()
    seconds = time.perf_counter() - start
    suite = play_suite(batched_policy(experiment.policy), TASK_DEFAULTS, episodes)
    np.savez(folder / "suite.npz", **suite)
    record = {
        "algo": algo,
        "seed": seed,
        "frames": experiment.total_frames,
        "agent_steps": experiment.total_frames * TASK_DEFAULTS["n_pursuers"],
        "train_seconds": seconds,
        "task": {"scenario": "mixed", **TASK_DEFAULTS},
        "settings": "recipe" if recipe else "benchmarl defaults",
        "reward_scale": reward_scale,
        "success": {name: float(suite[f"{name}/success"].mean()) for name in SUITE_SCENARIOS},
    }
    (folder / "run.json").write_text(json.dumps(record, indent=2))
    print(json.dumps(record))
    return folder


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m hunting_env.training.benchmarl_task", description=__doc__.split("\n")[0]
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
    args = parser.parse_args(argv)
    if args.reward_scale is not None and not args.reward_scale > 0:
        parser.error(f"--reward-scale {args.reward_scale}: allowed a number > 0")
    if args.frames < 1 or args.episodes < 1 or min(args.seed) < 0:
        parser.error("--frames and --episodes must be >= 1, --seed >= 0")
    torch.set_num_threads(1)
    for algo in args.algo:
        for seed in args.seed:
            folder = Path(args.out) / ("" if args.reward_scale is None else "reward_scaled")
            run(
                algo, seed, args.frames, folder, args.episodes, args.quick, args.recipe,
                args.reward_scale,
            )  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
