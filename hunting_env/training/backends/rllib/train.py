"""Multi-agent PPO with one shared policy in RLlib, locally or on a Ray cluster.

    python -m hunting_env.training.backends.rllib.train --scenario reactive --iterations 50
    python -m hunting_env.training.backends.rllib.train --address auto --num-env-runners 8 \
        --num-learners 2

The PettingZoo environment enters RLlib through ``ParallelPettingZooEnv``; every pursuer maps to
the module ``shared`` (parameter sharing). With ``--prey-agent`` the prey is the agent ``prey_0``
(``prey_mode="agent"``) and maps to a module of its own, ``prey``: one iteration trains both
sides of the zero-sum game. The paper's cooperative Lyapunov law runs inside
RLlib as the non-trainable module ``lyapunov`` (:class:`LyapunovRLModule`), and
``--compare`` evaluates it on the same evaluation settings as the learned module.

Each sampler steps ``--envs-per-runner`` episodes at once; ``--set FIELD=VALUE`` changes the task,
``--reward-scale`` the rewards while training, and ``--tolerance-curriculum FACTOR UNTIL`` loosens
the capture tolerances at first (``recipes/curriculum.py``). The shared pursuer module is written as
``model.pt`` and ``run.json`` (``backends/rllib/actor.py``), which the package plays without Ray
(``hunting-env benchmark --learned NAME=RUN``).

Without ``--address`` a local Ray instance starts with ``num_cpus=2``; with one, the script joins
that cluster (``ray start --head`` on one machine, ``ray start --address=HEAD:6379`` on the
others). Needs the ``rllib`` extra, in its own virtual environment (``ray[rllib]`` pins
gymnasium 1.2.2).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

try:
    from ray.rllib.core.columns import Columns
    from ray.rllib.core.rl_module.rl_module import RLModule
except ImportError as exc:  # run as a script without the extra: one line, not a traceback
    if __name__ != "__main__":
        raise
    print(
        f"python -m hunting_env.training.backends.rllib.train: error: {exc.name} is not installed; "
        "install the 'rllib' extra in a virtual environment of its own (docs/marl.md)",
        file=sys.stderr,
    )
    sys.exit(2)

from hunting_env.config.command_line import CommandParser, config_changes, fail
from hunting_env.training.backends.rllib.env import make_env, set_tolerances
from hunting_env.training.recipes.curriculum import ToleranceCurriculum

ENV_NAME = "hunting_env_parallel"


class LyapunovRLModule(RLModule):
    """The cooperative Lyapunov law (eq. 23) as a non-trainable RLlib module.

    ``model_config`` holds ``{"scenario": name, "overrides": {...}}`` for the task's scales.
    """

    def setup(self) -> None:
        from hunting_env import HuntingConfig
        from hunting_env.baselines import CooperativeLyapunovPolicy

        model_config = self.model_config or {}
        config = HuntingConfig.from_scenario(
            model_config.get("scenario", "reactive"), **model_config.get("overrides", {})
        )
        self._law = CooperativeLyapunovPolicy(config)

    def _forward_inference(self, batch, **kwargs):
        obs = batch[Columns.OBS]
        as_numpy = obs.detach().cpu().numpy() if hasattr(obs, "detach") else np.asarray(obs)
        actions = self._law(as_numpy)
        if hasattr(obs, "detach"):
            import torch

            return {Columns.ACTIONS: torch.as_tensor(actions)}
        return {Columns.ACTIONS: actions}

    def _forward_exploration(self, batch, **kwargs):
        return self._forward_inference(batch, **kwargs)

    def _forward_train(self, batch, **kwargs):
        raise NotImplementedError(
            "the Lyapunov module is scripted: keep it out of policies_to_train"
        )


def env_config_of(args: argparse.Namespace) -> dict:
    """What :func:`make_env` is given: the scenario, its changes (``--set``, ``--max-cycles``,
    the prey as an agent) and the training's reward scale."""
    overrides = {**getattr(args, "changes", {}), "max_cycles": args.max_cycles}
    if getattr(args, "prey_agent", False):
        overrides["prey_mode"] = "agent"
    return {
        "scenario": args.scenario,
        "overrides": overrides,
        "reward_scale": getattr(args, "reward_scale", 1.0),
    }


def build_config(args: argparse.Namespace, module: str = "shared"):
    """PPO with every pursuer mapped to ``module`` (``shared`` learns; ``lyapunov`` is scripted)."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.multi_rl_module import MultiRLModuleSpec
    from ray.rllib.core.rl_module.rl_module import RLModuleSpec

    env_config = env_config_of(args)
    overrides = env_config["overrides"]
    import hunting_env

    # Each module's spaces, given: with the prey an agent, the agents' spaces differ, and
    # RLlib cannot derive those of a module no agent is mapped to (``lyapunov`` while learning).
    env = hunting_env.parallel_env(scenario=args.scenario, **overrides)
    spaces = {
        side: {
            "observation_space": env.observation_space(agent),
            "action_space": env.action_space(agent),
        }
        for side, agent in (("pursuer", "pursuer_0"), ("prey", env.prey_agent))
        if agent is not None
    }
    network = {
        "fcnet_hiddens": list(args.hidden),
        "fcnet_activation": "tanh",
        "vf_share_layers": False,  # the actor and the critic apart, as in the package's recipes
    }
    modules = {"shared": RLModuleSpec(**spaces["pursuer"], model_config=network)}
    if "prey" in spaces:
        modules["prey"] = RLModuleSpec(**spaces["prey"], model_config=network)

    def module_of(agent_id, episode, **kwargs):
        return "prey" if agent_id == "prey_0" else module

    return (
        PPOConfig()
        .environment(ENV_NAME, env_config=env_config)
        .env_runners(
            num_env_runners=args.num_env_runners,
            num_envs_per_env_runner=args.envs_per_runner,
            rollout_fragment_length="auto",
        )
        .learners(num_learners=args.num_learners)
        .multi_agent(
            policies={*modules, "lyapunov"},
            policy_mapping_fn=module_of,
            policies_to_train=list(modules),
        )
        .rl_module(
            rl_module_spec=MultiRLModuleSpec(
                rl_module_specs={
                    **modules,
                    "lyapunov": RLModuleSpec(
                        module_class=LyapunovRLModule, model_config=env_config, **spaces["pursuer"]
                    ),
                }
            )
        )
        .training(
            train_batch_size_per_learner=args.batch_size,
            minibatch_size=min(args.batch_size, args.minibatch_size),
            num_epochs=args.epochs,
            lr=args.lr,
            gamma=0.99,
            lambda_=0.95,
            clip_param=0.2,
            entropy_coeff=args.entropy_coef,
            grad_clip=0.5,
        )
        .evaluation(
            evaluation_interval=None,
            evaluation_duration=args.eval_episodes,
            evaluation_duration_unit="episodes",
            evaluation_num_env_runners=0,
        )
        .debugging(seed=args.seed)
    )


def episode_return(results: dict) -> float | None:
    runners = results.get("env_runners", results)
    value = runners.get("episode_return_mean")
    return None if value is None or not np.isfinite(value) else float(value)


def train_iterations(
    algo, iterations: int, curriculum: ToleranceCurriculum | None = None, n_pursuers: int = 3
) -> tuple[list[dict], float]:
    """Run ``iterations`` of ``algo.train()``, the samplers' tolerances set by ``curriculum``
    before each (from the pursuers' agent-steps so far); each iteration's record, and the
    seconds they took."""
    history = []
    start = time.perf_counter()
    steps = 0
    for iteration in range(iterations):
        began = time.perf_counter()
        if curriculum is not None:
            set_tolerances(algo, curriculum, steps * n_pursuers)
        results = algo.train()
        steps = results["env_runners"]["num_env_steps_sampled_lifetime"]
        history.append(
            {
                "iteration": iteration + 1,
                # the modules this iteration updated (RLlib reports each learner module's stats)
                "modules_trained": sorted(
                    module
                    for module, stats in results.get("learners", {}).items()
                    if not module.startswith("__") and stats.get("num_module_steps_trained", 0) > 0
                ),
                "env_steps": int(steps),
                "episode_return_mean": episode_return(results),
                # the first iteration also pays for compiling and warming up the learner
                "seconds": time.perf_counter() - began,
            }
        )
        print(
            f"iteration {iteration + 1}: {int(steps)} env steps, "
            f"return {history[-1]['episode_return_mean']}, {history[-1]['seconds']:.1f} s"
        )
    return history, time.perf_counter() - start


def build_parser() -> CommandParser:
    """The options of ``hunting-env train --backend rllib``."""
    parser = CommandParser("hunting-env train --backend rllib", description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="reactive", help="scenario name")
    parser.add_argument("--iterations", type=int, default=20, help="training iterations")
    parser.add_argument(
        "--address",
        default=None,
        help="Ray cluster address ('auto' or HOST:PORT); default: a local instance",
    )
    parser.add_argument(
        "--num-env-runners",
        type=int,
        default=0,
        help="remote sampling workers (0: sample in the driver)",
    )
    parser.add_argument(
        "--num-learners", type=int, default=0, help="remote learners (0: learn in the driver)"
    )
    parser.add_argument(
        "--batch-size",
        type=int,
        default=4000,
        help="env-steps sampled per iteration (each is one agent-step per pursuer)",
    )
    parser.add_argument(
        "--envs-per-runner",
        type=int,
        default=8,
        help="episodes each sampler steps at once (one batched forward pass for all)",
    )
    parser.add_argument(
        "--hidden", type=int, nargs="+", default=[64, 64], help="hidden widths of each network"
    )
    parser.add_argument("--epochs", type=int, default=10, help="PPO epochs per iteration")
    parser.add_argument(
        "--minibatch-size", type=int, default=512, help="rows of each module per gradient step"
    )
    parser.add_argument("--lr", type=float, default=3e-4, help="learning rate")
    parser.add_argument("--entropy-coef", type=float, default=0.0, help="entropy bonus")
    parser.add_argument(
        "--reward-scale", type=float, default=1.0, help="factor on every reward while training"
    )
    parser.add_argument(
        "--tolerance-curriculum",
        nargs=2,
        type=float,
        metavar=("FACTOR", "UNTIL"),
        default=None,
        help="capture tolerances FACTOR times the task's at first, the task's by agent-step UNTIL",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="change a HuntingConfig field of the task (repeatable)",
    )
    parser.add_argument("--max-cycles", type=int, default=500, help="steps per episode")
    parser.add_argument("--eval-episodes", type=int, default=5, help="episodes per evaluation")
    parser.add_argument("--seed", type=int, default=0, help="seed")
    parser.add_argument("--compare", action="store_true", help="also evaluate the Lyapunov module")
    parser.add_argument(
        "--prey-agent",
        action="store_true",
        help="the prey is the agent prey_0 with a module of its own, trained with the pursuers",
    )
    parser.add_output_folder("--out", default="runs/rllib", help="output folder")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if min(args.iterations, args.batch_size, args.epochs, args.max_cycles, args.eval_episodes) < 1:
        parser.error(
            "--iterations, --batch-size, --epochs, --max-cycles, --eval-episodes must be >= 1"
        )
    if min(args.envs_per_runner, args.minibatch_size, *args.hidden) < 1 or args.reward_scale <= 0:
        parser.error(
            "--envs-per-runner, --minibatch-size, --hidden must be >= 1; --reward-scale > 0"
        )
    from hunting_env import HuntingConfig

    try:
        args.changes = config_changes(args.set)
        cfg = HuntingConfig.from_scenario(args.scenario, **args.changes, max_cycles=args.max_cycles)
        curriculum = ToleranceCurriculum.from_option(
            args.tolerance_curriculum, "--tolerance-curriculum"
        )
    except (TypeError, ValueError) as exc:
        return fail(parser.prog, exc)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)  # everything is checked; RLlib writes inside
    import ray
    from ray.tune.registry import register_env

    launched = time.perf_counter()
    if args.address:
        ray.init(address=args.address)
    else:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    register_env(ENV_NAME, make_env)
    algo = build_config(args).build_algo()
    # Ray's start and the algorithm's build come before the first iteration: tens of seconds
    setup_seconds = time.perf_counter() - launched
    print(f"Ray started and the algorithm built in {setup_seconds:.1f} s")
    history, seconds = train_iterations(algo, args.iterations, curriculum, cfg.n_pursuers)
    if not args.prey_agent:
        from hunting_env.training.backends.rllib.actor import write_pursuers_run

        write_pursuers_run(algo.get_module("shared"), args, cfg, history, seconds, out)
    summary = {
        "args": vars(args),
        "history": history,
        "setup_seconds": setup_seconds,
        "train_seconds": seconds,
        "env_steps_per_s": history[-1]["env_steps"] / seconds,
        "learned_eval_return": episode_return(algo.evaluate().get("env_runners", {})),
    }
    algo.stop()
    if args.compare:
        scripted = build_config(args, module="lyapunov").build_algo()
        summary["lyapunov_eval_return"] = episode_return(scripted.evaluate().get("env_runners", {}))
        scripted.stop()
    (out / "rllib_summary.json").write_text(json.dumps(summary, indent=2, default=str))
    print(json.dumps({k: v for k, v in summary.items() if k != "history"}, indent=2, default=str))
    ray.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
