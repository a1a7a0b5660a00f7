"""MAPPO or IPPO on Hunting-v2 with BenchMARL, on BenchMARL's own configuration.

    python examples/benchmarl_ppo.py --algo mappo --agent-steps 10000000 --seed 0 \\
        --out runs/examples/benchmarl_mappo_s0

BenchMARL 1.5.2 lives in a virtual environment of its own (docs/marl.md, "BenchMARL"). The task
is hunting-env's ``mixed`` in BenchMARL's layout: the task class
``hunting_env.training.backends.benchmarl.task.HuntingTask`` and its config
``examples/benchmarl/conf/task/hunting/mixed.yaml`` (copy both into BenchMARL's ``environments/``
and ``conf/task/`` to run it from BenchMARL's own command line). The algorithm is BenchMARL's
shipped ``mappo.yaml`` / ``ippo.yaml``, the networks its ``mlp.yaml`` (two layers of 256, tanh),
the experiment its ``base_experiment.yaml`` (gamma 0.99, Adam at 5e-5, gradients clipped at 5,
no entropy bonus, advantages not normalised). What is changed is what fits the run to this
machine (docs/train_with_your_library.md):

- the budget: ``max_n_frames`` from ``--agent-steps`` (a frame is one step of one episode, three
  agent-steps);
- the batch: 20,000 frames from 100 episodes at once (``--frames-per-batch``; BenchMARL's 6,000
  from 10), in BenchMARL's 45 passes of minibatches of 400 (about 70 s a batch on one core
  here, 4.5 M agent-steps in about 90 minutes); ``--minibatch-iters`` changes the passes (10
  take a fifth of the time and left one seed of three without a capture,
  docs/train_with_your_library.md, "Results");
- the logging: the CSV logger only, no rendering, about ten evaluations a run, and a
  checkpoint at the end (BenchMARL's ``restore_file`` restores it).

The run writes ``result.json`` (capture rates on unseen episodes, ``suite.py``; agent-steps,
wall-clock, the curve of the training batches) in ``--out``, beside BenchMARL's own output, and
the trained actor as a run that plays without BenchMARL (``model.pt`` and ``run.json``, read by
``hunting-env benchmark --learned NAME=FOLDER`` and ``hunting-env evaluate --policy FOLDER``).
``--restore CHECKPOINT`` loads a finished run's BenchMARL checkpoint instead of training, and
writes its actor and plays its episodes again. ``--resume`` goes on training the finished run in
``--out`` to a larger ``--agent-steps`` from its last checkpoint (BenchMARL's ``restore_file``:
the losses, the collector's frame count, the iteration; Adam's state, which BenchMARL's
checkpoint leaves out, is added to it by the run), so that a run longer than a sitting is
trained in parts; the curve and the wall-clock go on from the finished part's.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import torch
import yaml
from benchmarl.algorithms import IppoConfig, MappoConfig
from benchmarl.experiment import Experiment, ExperimentConfig
from benchmarl.experiment.callback import Callback
from benchmarl.models.mlp import MlpConfig
from suite import capture_rates

from hunting_env import HuntingConfig
from hunting_env.observe.observation import obs_dim
from hunting_env.training.backends.benchmarl.experiment import batched_policy, export_actor
from hunting_env.training.backends.benchmarl.task import HuntingTask
from hunting_env.training.runs.record import playable_record

TASK_CONFIG = Path(__file__).parent / "benchmarl" / "conf" / "task" / "hunting" / "mixed.yaml"
ALGORITHMS = {"mappo": MappoConfig, "ippo": IppoConfig}
FRAMES_PER_BATCH = 20_000
ENVS_PER_BATCH = 100
RESUME_SETTINGS = ("algo", "seed", "frames_per_batch", "envs_per_batch", "minibatch_iters")
"""The settings a resumed run must share with the run it goes on with."""


def task_config(path: Path = TASK_CONFIG) -> dict:
    """The task's config from its YAML (BenchMARL's layout: a ``defaults`` list, then the
    fields), checked as ``HuntingConfig`` fields before any work."""
    config = yaml.safe_load(path.read_text())
    config.pop("defaults", None)
    HuntingConfig.from_scenario("mixed", **config)  # refuses an unknown field or a bad value
    return config


class TrainingCurve(Callback):
    """Each collected batch's mean step reward and share of ended episodes captured."""

    def __init__(self, n_agents: int, points: list | None = None, seconds: float = 0.0):
        super().__init__()
        self.n_agents, self.points = n_agents, list(points or [])
        self.started = time.perf_counter() - seconds  # a resumed run's clock goes on

    def on_batch_collected(self, batch) -> None:
        done = batch.get(("next", "done")).squeeze(-1)
        reward = batch.get(("next", "pursuer", "reward"))
        captured = batch.get(("next", "terminated")).squeeze(-1)[done]
        self.points.append(
            {
                "agent_steps": self.experiment.total_frames * self.n_agents,  # this batch counted
                "seconds": time.perf_counter() - self.started,
                "mean_step_reward": float(reward.mean()),
                "capture_rate": float(captured.float().mean()) if done.any() else None,
            }
        )
        print(json.dumps(self.points[-1]), flush=True)


class OptimizerState(Callback):
    """Adam's state in BenchMARL's checkpoint, which holds the losses but not their optimisers,
    so that a resumed run goes on with Adam's moments instead of starting them afresh (the
    random streams are seeded again, so a resumed run is not the uninterrupted one bit for bit)."""

    KEY = "optimizers"

    def on_state_dict(self, state_dict) -> None:
        state_dict[self.KEY] = {
            group: {name: optimizer.state_dict() for name, optimizer in optimizers.items()}
            for group, optimizers in self.experiment.optimizers.items()
        }

    def on_load_state_dict(self, state_dict) -> None:
        for group, optimizers in state_dict.get(self.KEY, {}).items():  # older runs have none
            for name, state in optimizers.items():
                self.experiment.optimizers[group][name].load_state_dict(state)


def finished_run(args: argparse.Namespace) -> tuple[dict, Path]:
    """The result and the last checkpoint of the run in ``args.out`` that ``--resume`` goes on
    with, refused when it is missing, was trained with other settings or has already trained
    ``args.agent_steps``."""
    result, found = args.out / "result.json", list(args.out.glob("*/checkpoints/checkpoint_*.pt"))
    if not result.exists() or not found:
        raise SystemExit(f"--resume: {args.out} holds no finished run (result.json, checkpoints/)")
    finished = json.loads(result.read_text())
    differ = [k for k in RESUME_SETTINGS if finished["args"].get(k) != getattr(args, k)]
    if differ:
        raise SystemExit(f"--resume: {args.out} was trained with other {', '.join(differ)}")
    if finished["agent_steps"] >= args.agent_steps:
        raise SystemExit(
            f"--resume: {args.out} has trained {finished['agent_steps']} agent-steps;"
            f" --agent-steps must be more, not {args.agent_steps}"
        )
    return finished, max(found, key=lambda path: int(path.stem.split("_")[-1]))


def passes(given: int | None) -> int:
    """The passes over each batch: ``given``, or BenchMARL's own (``base_experiment.yaml``'s
    ``on_policy_n_minibatch_iters``, 45) when not given."""
    return ExperimentConfig.get_from_yaml().on_policy_n_minibatch_iters if given is None else given


def experiment_config(
    args: argparse.Namespace, n_agents: int, restore: Path | None = None
) -> ExperimentConfig:
    """BenchMARL's ``base_experiment.yaml`` with the budget, batch shapes and logging above,
    restored from the checkpoint ``restore`` when given."""
    config = ExperimentConfig.get_from_yaml()
    config.max_n_frames = args.agent_steps // n_agents
    config.on_policy_collected_frames_per_batch = args.frames_per_batch
    config.on_policy_n_envs_per_worker = args.envs_per_batch
    config.on_policy_n_minibatch_iters = args.minibatch_iters
    config.loggers = ["csv"]
    config.render = False
    config.save_folder = str(args.out)
    config.checkpoint_at_end = True  # the trained experiment, to restore or to play again
    config.restore_file = str(restore) if restore else None
    per_batch = args.frames_per_batch
    config.evaluation_interval = max(config.max_n_frames // 10 // per_batch, 1) * per_batch
    return config


def write_actor(experiment: Experiment, args: argparse.Namespace, task: dict) -> None:
    """The trained actor as a run folder in ``args.out`` that the package plays without
    BenchMARL (``hunting_env/training/backends/benchmarl/policy.py``): ``model.pt`` and the
    ``run.json`` that says how to build its observations."""
    cfg = HuntingConfig.from_scenario("mixed", **task)
    model = experiment.model_config
    network = export_actor(experiment.policy, model, obs_dim(cfg), args.out / "model.pt")
    record = {
        "library": "benchmarl",
        "algo": args.algo,
        "seed": args.seed,
        "agent_steps": experiment.total_frames * cfg.n_pursuers,
        **playable_record(cfg, args.algo, args.seed, "mixed", "benchmarl"),
        "network": network,
    }
    (args.out / "run.json").write_text(json.dumps(record, indent=2))


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--algo", choices=sorted(ALGORITHMS), default="mappo")
    parser.add_argument("--agent-steps", type=int, default=10_000_000, help="training budget")
    parser.add_argument("--frames-per-batch", type=int, default=FRAMES_PER_BATCH)
    parser.add_argument("--envs-per-batch", type=int, default=ENVS_PER_BATCH)
    parser.add_argument("--minibatch-iters", type=int, help="passes over a batch (BenchMARL's 45)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--out", type=Path, default=Path("runs/examples/benchmarl"))
    again = parser.add_mutually_exclusive_group()
    again.add_argument("--restore", type=Path, help="a finished run's BenchMARL checkpoint")
    again.add_argument("--resume", action="store_true", help="train the run in --out on")
    args = parser.parse_args(argv)
    args.minibatch_iters = passes(args.minibatch_iters)  # result.json records what was trained
    if args.minibatch_iters < 1 or args.agent_steps < 1:
        parser.error("--minibatch-iters and --agent-steps must be >= 1")
    finished, checkpoint = finished_run(args) if args.resume else ({}, args.restore)
    config = task_config()
    n = config["n_pursuers"]
    args.out.mkdir(parents=True, exist_ok=True)
    curve = TrainingCurve(n, finished.get("curve"), finished.get("seconds", 0.0))
    experiment = Experiment(
        task=HuntingTask.MIXED.get_task(config=config),
        algorithm_config=ALGORITHMS[args.algo].get_from_yaml(),
        model_config=MlpConfig.get_from_yaml(),
        critic_model_config=MlpConfig.get_from_yaml(),
        seed=args.seed,
        config=experiment_config(args, n, checkpoint),
        callbacks=[curve, OptimizerState()],
    )
    if args.restore is None:
        experiment.run()
    write_actor(experiment, args, config)
    result = {
        "library": "benchmarl",
        "algorithm": args.algo,
        "args": {**vars(args), "out": str(args.out)},
        "agent_steps": experiment.total_frames * n,
        "seconds": time.perf_counter() - curve.started,
        "curve": curve.points,
        "capture": capture_rates(batched_policy(experiment.policy), args.eval_episodes),
    }
    if args.restore is not None:  # the curve and the wall-clock are the finished run's
        finished = json.loads((args.out / "result.json").read_text())
        result = {**finished, "capture": result["capture"]}
    (args.out / "result.json").write_text(json.dumps(result, indent=2))
    print(json.dumps(result["capture"]))
    return result


if __name__ == "__main__":
    torch.set_num_threads(1)
    main()
