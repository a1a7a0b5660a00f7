"""PPO on Hunting-v2 with RLlib, on ``PPOConfig()``'s defaults: one module shared by the pursuers.

    python examples/rllib_ppo.py --agent-steps 3000000 --seed 0 --out runs/examples/rllib_s0

RLlib lives in a virtual environment of its own (``ray[rllib]`` pins gymnasium 1.2.2;
docs/marl.md, "RLlib on Ray"). The environment is the PettingZoo one, ``hunting_v2``'s ``mixed``,
through RLlib's ``ParallelPettingZooEnv``; every pursuer maps to the module ``shared``. The
algorithm is ``PPOConfig()`` as RLlib ships it (Adam at 5e-5, gamma 0.99, lambda 1, clip 0.3,
the value loss clipped at 10, the KL penalty, no entropy bonus, two layers of 256 with tanh and a
separate value network), and so is its training batch: 4,000 environment steps, 30 epochs of
minibatches of 128. What is changed is what fits the run to this machine
(docs/train_with_your_library.md):

- the budget: ``--agent-steps`` of training (3 M take about 105 minutes on one core here);
- the sampling: in the driver, 40 episodes at once (``--envs-per-runner``; RLlib's two sampler
  processes of one episode each, which on two cores compete with the learner);
- evaluation at the end, in this process, on the suite's unseen episodes.

``--batch-size``, ``--minibatch-size`` and ``--epochs`` change the training batch. A batch of
20,000 in 10 epochs of 1,000, a 23rd of RLlib's gradient steps per sample, captured nothing
within 10 M agent-steps (docs/train_with_your_library.md, "Results"). ``--vf-clip-param``
changes one algorithm setting, RLlib's clip of the value loss (10 on the squared error), for the
measurement there. The curve records the critic's explained variance and its unclipped loss
beside the return.

Every ``--checkpoint-every`` training iterations (and at the end) the run saves RLlib's whole
algorithm (``Algorithm.save_to_path``: the module, Adam's state, the counters) in
``--out``/``checkpoint`` with the curve so far in ``--out``/``progress.json``; ``--resume``
restores both and trains on to ``--agent-steps``, so that a run longer than a sitting is trained
in parts (a part stopped by a kill loses the iterations since its last checkpoint).

The run writes ``result.json`` (capture rates, ``suite.py``; agent-steps, wall-clock, the curve of
training iterations) in ``--out``, and the shared module's actor as a run the package plays
without Ray (``model.pt`` and ``run.json``, ``hunting_env/training/backends/rllib/actor.py``),
which ``hunting-env benchmark --learned NAME=FOLDER`` plays.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np
import torch
from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.callbacks.callbacks import RLlibCallback
from ray.rllib.core.columns import Columns
from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv
from ray.tune.registry import register_env
from suite import capture_rates

from hunting_env import hunting_v2
from hunting_env.observe.observation import obs_dim
from hunting_env.training.backends.rllib.actor import export_actor
from hunting_env.training.runs.record import playable_record

ENV_NAME = "hunting_v2_mixed"
CHANGEABLE = {
    "batch_size": "train_batch_size_per_learner",
    "minibatch_size": "minibatch_size",
    "epochs": "num_epochs",
    "vf_clip_param": "vf_clip_param",
}
"""The options that change a ``PPOConfig()`` setting when given (its training batch and value
clip), by the setting each changes; left out, the setting is RLlib's."""
ENVS_PER_RUNNER = 40
CHECKPOINT, PROGRESS = "checkpoint", "progress.json"
TRAINING_SETTINGS = (*CHANGEABLE, "envs_per_runner", "seed")
"""The settings a resumed run must share with the run it goes on with."""
CRITIC_STATISTICS = ("vf_explained_var", "vf_loss_unclipped")
"""What the curve records of the learner's critic (RLlib's PPO learner results)."""


def _number(value) -> float | None:
    """A statistic (a numpy or torch scalar) as a float for the JSON curve, ``None`` where RLlib
    has none or it is not finite (JSON has no NaN)."""
    if value is None or not math.isfinite(float(value)):
        return None
    return float(value)


def settings(args: argparse.Namespace) -> dict:
    """The run's options for ``result.json``: the output folder as text, an infinite
    ``--vf-clip-param`` as ``"inf"`` (JSON has no infinity)."""
    clip = args.vf_clip_param
    return {
        **vars(args),
        "out": str(args.out),
        "vf_clip_param": clip if clip is None or math.isfinite(clip) else str(clip),
    }


class CaptureRate(RLlibCallback):
    """Each training episode's capture (the pursuers' ``is_success`` at its end), which RLlib
    averages over an iteration's episodes as ``env_runners/capture_rate``."""

    def on_episode_end(self, *, episode, metrics_logger, **kwargs) -> None:
        infos = episode.get_infos(-1)
        captured = float(bool(infos.get("pursuer_0", {}).get("is_success", False)))
        metrics_logger.log_value("capture_rate", captured, reduce="mean")


def make_env(env_config=None) -> ParallelPettingZooEnv:
    """``hunting_v2``'s ``mixed`` as RLlib's multi-agent environment."""
    return ParallelPettingZooEnv(hunting_v2.parallel_env(scenario="mixed"))


def build_config(args: argparse.Namespace) -> PPOConfig:
    """``PPOConfig()`` with the environment, the shared module, the sampling above and the
    settings of the ``CHANGEABLE`` options that ``args`` gives."""
    register_env(ENV_NAME, make_env)
    return (
        PPOConfig()
        .environment(ENV_NAME)
        .env_runners(num_env_runners=0, num_envs_per_env_runner=args.envs_per_runner)
        .multi_agent(policies={"shared"}, policy_mapping_fn=lambda agent_id, *a, **k: "shared")
        .training(
            **{
                setting: getattr(args, option)
                for option, setting in CHANGEABLE.items()
                if getattr(args, option) is not None
            }
        )
        .callbacks(CaptureRate)
        .debugging(seed=args.seed)
    )


def deterministic(module):
    """The shared module as a batched policy: observations ``(B, n, d)`` to the means of its
    Gaussian, clipped to the action bounds."""

    def predict(obs: np.ndarray) -> np.ndarray:
        flat = torch.as_tensor(np.array(obs, dtype=np.float32).reshape(-1, obs.shape[-1]))
        with torch.no_grad():
            out = module.forward_inference({Columns.OBS: flat})[Columns.ACTION_DIST_INPUTS]
        mean = out[:, : out.shape[-1] // 2].numpy()
        return np.clip(mean, -1.0, 1.0).reshape(*obs.shape[:-1], -1)

    return predict


def write_actor(module, args: argparse.Namespace, agent_steps: int) -> None:
    """The shared module's actor as a run folder in ``args.out`` that the package plays without
    Ray: ``model.pt`` (checked against the module) and the ``run.json`` that says how to build
    its observations. ``PPOConfig()``'s module is two layers of 256 with tanh."""
    cfg = hunting_v2.parallel_env(scenario="mixed").config
    network = export_actor(module, [256, 256], obs_dim(cfg), args.out / "model.pt")
    record = {
        "library": "rllib",
        "algo": "ppo",
        "seed": args.seed,
        "agent_steps": agent_steps,
        **playable_record(cfg, "ppo", args.seed, "mixed", "rllib"),
        "network": network,
    }
    (args.out / "run.json").write_text(json.dumps(record, indent=2, default=str))


def progress(args: argparse.Namespace) -> tuple[list[dict], float]:
    """The curve and the training seconds of the run in ``args.out`` that ``--resume`` goes on
    with, refused if that run was trained with other settings than ``args``."""
    path = args.out / PROGRESS
    if not path.is_file() or not (args.out / CHECKPOINT).is_dir():
        raise SystemExit(
            f"--resume: {args.out} holds no {CHECKPOINT}/ and {PROGRESS} to go on from"
        )
    saved = json.loads(path.read_text())
    ours = settings(args)
    differ = [key for key in TRAINING_SETTINGS if saved["args"].get(key) != ours.get(key)]
    if differ:
        raise SystemExit(f"--resume: {args.out} was trained with other {', '.join(differ)}")
    return saved["curve"], saved["seconds"]


def save(algo, args: argparse.Namespace, curve: list[dict], seconds: float) -> None:
    """RLlib's algorithm as ``args.out``/checkpoint and the curve so far beside it."""
    algo.save_to_path((args.out / CHECKPOINT).resolve())
    record = {"args": settings(args), "curve": curve, "seconds": seconds}
    (args.out / PROGRESS).write_text(json.dumps(record, indent=2, allow_nan=False))


def train(algo, args: argparse.Namespace, curve: list[dict], seconds: float) -> float:
    """Training iterations until ``args.agent_steps`` agent-steps have been sampled (RLlib's
    lifetime count, which a checkpoint carries), each appended to ``curve``, a checkpoint every
    ``args.checkpoint_every``; returns the training seconds, ``seconds`` of them before."""
    started = time.perf_counter() - seconds
    agent_steps = curve[-1]["agent_steps"] if curve else 0
    while agent_steps < args.agent_steps:
        results = algo.train()
        runners, learner = results["env_runners"], results.get("learners", {}).get("shared", {})
        agent_steps = int(sum(runners["num_agent_steps_sampled_lifetime"].values()))
        curve.append(
            {
                "agent_steps": agent_steps,
                "seconds": time.perf_counter() - started,
                "episode_return_mean": _number(runners.get("episode_return_mean")),
                "capture_rate": _number(runners.get("capture_rate")),
                **{key: _number(learner.get(key)) for key in CRITIC_STATISTICS},
            }
        )
        print(json.dumps(curve[-1]), flush=True)
        if len(curve) % args.checkpoint_every == 0:
            save(algo, args, curve, curve[-1]["seconds"])
    seconds = curve[-1]["seconds"]  # a run trains at least once, a resumed one has trained
    save(algo, args, curve, seconds)
    return seconds


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--agent-steps", type=int, default=3_000_000, help="training budget")
    parser.add_argument("--batch-size", type=int, help="environment steps a batch (4,000)")
    parser.add_argument("--minibatch-size", type=int, help="RLlib's minibatch (128)")
    parser.add_argument("--epochs", type=int, help="RLlib's epochs over a batch (30)")
    parser.add_argument("--envs-per-runner", type=int, default=ENVS_PER_RUNNER)
    parser.add_argument("--vf-clip-param", type=float, help="RLlib's value-loss clip (10)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--checkpoint-every", type=int, default=25, help="training iterations")
    parser.add_argument("--resume", action="store_true", help="go on with the run in --out")
    parser.add_argument("--out", type=Path, default=Path("runs/examples/rllib"))
    args = parser.parse_args(argv)
    for option in ("agent_steps", "checkpoint_every"):
        if getattr(args, option) < 1:
            parser.error(f"--{option.replace('_', '-')} must be >= 1, not {getattr(args, option)}")
    args.out.mkdir(parents=True, exist_ok=True)
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    config = build_config(args)
    for option, setting in CHANGEABLE.items():  # result.json records the settings trained with
        setattr(args, option, getattr(config, setting))
    curve, seconds = progress(args) if args.resume else ([], 0.0)
    algo = config.build_algo()
    if args.resume:
        algo.restore_from_path((args.out / CHECKPOINT).resolve())
    seconds = train(algo, args, curve, seconds)
    write_actor(algo.get_module("shared"), args, curve[-1]["agent_steps"])
    result = {
        "library": "rllib",
        "algorithm": "ppo",
        "args": settings(args),
        "agent_steps": curve[-1]["agent_steps"],
        "seconds": seconds,
        "curve": curve,
        "capture": capture_rates(deterministic(algo.get_module("shared")), args.eval_episodes),
    }
    algo.stop()
    ray.shutdown()
    (args.out / "result.json").write_text(
        json.dumps(result, indent=2, default=float, allow_nan=False)
    )
    print(json.dumps(result["capture"]))
    return result


if __name__ == "__main__":
    main()
