"""MAPPO and IPPO in TorchRL on the native batched environment
(``hunting_env/envs/torchrl_env.py``).

    hunting-env train --backend torchrl --algo mappo --seed 0
    hunting-env train --backend torchrl --algo ippo --seeds 0 1 2 --timesteps 10000000

(``python -m hunting_env.training.train --backend torchrl ...`` is the same command.)

One actor, shared by every pursuer, acts on the pursuer's own observation; MAPPO's critic sees the
global ``state``, IPPO's the pursuer's own observation (``backends/torchrl/models.py``). Advantages
are TorchRL's GAE over each pursuer's reward; the loss is TorchRL's ``ClipPPOLoss``. Hyperparameters
come from ``hunting_env/training/recipes/hyperparams/<algo>.yml``, in the SB3 files' layout: the
``mixture`` may vary any config field but ``n_pursuers`` (the centralised critic's input has one
size), and ``batch_size`` counts agent-steps, as SB3's does.

A run writes, under ``<out>/<scenario>/<algo>_s<seed>/``: ``model.pt`` (actor and critic
weights), ``run.json``, ``checkpoints/`` (everything needed by ``--resume``), validation
success rates and wall-clock in ``eval/evaluations.npz`` (the layout of the SB3 runs, so that
``hunting-env evaluate`` draws the learning curves of both), and TensorBoard logs in ``tb/``.
``hunting-env evaluate --learned NAME=GLOB`` plays the run through
``backends.torchrl.models.TorchRLPolicy``.
"""

from __future__ import annotations

import dataclasses
import json
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torchrl
from tensordict import TensorDict
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.objectives import ClipPPOLoss, ValueEstimators

from hunting_env import HuntingConfig
from hunting_env.envs.torchrl_env import PURSUER_GROUP, HuntingTorchRLEnv
from hunting_env.observe.observation import obs_fields
from hunting_env.paper.episodes import play
from hunting_env.training.backends.torchrl.files import (
    last_checkpoint,
    save_checkpoint,
    save_evaluations,
)
from hunting_env.training.backends.torchrl.memory import (
    IS_INIT,
    MEMORY,
    NEXT_MEMORY,
    RecurrentActorPolicy,
    make_recurrent_actor,
)
from hunting_env.training.backends.torchrl.models import make_actor, make_critic, mean_actions
from hunting_env.training.backends.torchrl.settings import (
    VALIDATION_SEED,
    ReturnNormalizer,
    learning_rate,
    load_settings,
)
from hunting_env.training.recipes.curriculum import ToleranceCurriculum
from hunting_env.training.recipes.hyperparams import (
    announce_rounding,
    mixture_configs,
    validation_configs,
    whole_rollouts,
    with_changes,
)
from hunting_env.training.runs.atomic import write_text
from hunting_env.training.runs.record import CheckpointError


class Trainer:
    """One MAPPO or IPPO run: environments, networks, loss and optimiser, and its state."""

    def __init__(self, args, params: dict[str, Any]) -> None:
        self.args, self.params = args, params
        config = HuntingConfig.from_scenario(args.scenario, **params["env_kwargs"])
        self.config = config
        self.train_configs = mixture_configs(config, params["mixture"])
        episodes = params["n_envs"]
        # one environment over every configuration of the mixture: one step call per step
        self.env = env = HuntingTorchRLEnv(self.train_configs, num_envs=episodes, seed=args.seed)
        self.n = config.n_pursuers
        self.obs_size = env.observation_spec[PURSUER_GROUP, "observation"].shape[-1]
        state_size = env.observation_spec["state"].shape[-1]
        net = params["policy_kwargs"]
        torch.manual_seed(args.seed)
        self.recurrent = "memory" in net
        """Whether the actor remembers (``policy_kwargs.memory``, ``memory.py``)."""
        self.actor = (make_recurrent_actor if self.recurrent else make_actor)(self.obs_size, net)
        self.actor_module = self.actor.module[0].module
        self.actor_network = self.actor_module.network if self.recurrent else self.actor_module
        """The actor's plain network (observation to mean and scale), what ``model.pt`` holds."""
        self.critic = make_critic(args.algo, self.obs_size, state_size, self.n, net)
        self.loss = ClipPPOLoss(
            self.actor,
            self.critic,
            clip_epsilon=params["clip_range"],
            entropy_coeff=params["ent_coef"],
            critic_coeff=params["vf_coef"],
            loss_critic_type="l2",  # SB3's value loss
            normalize_advantage=True,
            # over the batch and the pursuers together (the trailing axis has size 1)
            normalize_advantage_exclude_dims=(-1,),
        )
        group = PURSUER_GROUP
        self.loss.set_keys(
            reward=(group, "reward"),
            action=(group, "action"),
            value=(group, "state_value"),
            done=(group, "done"),
            terminated=(group, "terminated"),
            advantage=(group, "advantage"),
            value_target=(group, "value_target"),
        )
        self.loss.make_value_estimator(
            ValueEstimators.GAE, gamma=params["gamma"], lmbda=params["gae_lambda"]
        )
        self.optimizer = torch.optim.Adam(self.loss.parameters(), lr=1e-3)
        normalize = params["normalize"]
        self.reward_normalizer = (
            ReturnNormalizer(normalize.get("gamma", params["gamma"]))
            if normalize.get("norm_reward", False)
            else None
        )
        self.curriculum = ToleranceCurriculum.from_hyperparams(
            params.get("tolerance_curriculum"), "run"
        )
        self.agent_steps = 0
        self.train_seconds = 0.0
        self.evaluations: dict[str, list] = {
            key: [] for key in ("timesteps", "walltime", "successes", "scenario_successes")
        }
        self._td = env.reset()
        if self.recurrent:  # every episode starts with the state forgotten
            episodes = env.batch_size[0]
            self._td.set(MEMORY, torch.zeros(episodes, self.n, self.actor_network.state_size))
            self._td.set(IS_INIT, torch.ones(episodes, 1, dtype=torch.bool))

    # --- one iteration -------------------------------------------------------------------------
    def collect(self) -> TensorDict:
        """``n_steps`` steps of every episode with the current policy: ``(B, n_steps)``."""
        steps: list[TensorDict] = []
        # sampled actions: TorchRL's actors act with their mean unless told to explore
        with torch.no_grad(), set_exploration_type(ExplorationType.RANDOM):
            for _ in range(self.params["n_steps"]):
                step, self._td = self.env.step_and_maybe_reset(self.actor(self._td))
                if self.recurrent:  # the state goes on, forgotten where an episode ended
                    done = step.get(("next", "done"))
                    self._td.set(MEMORY, step.get(NEXT_MEMORY) * ~done.unsqueeze(-1))
                    self._td.set(IS_INIT, done.clone())
                steps.append(step)
        return torch.stack(steps, dim=1)

    def minibatches(self, data: TensorDict):
        """One epoch's minibatches of about ``batch_size`` agent-steps: shuffled steps, or,
        for a recurrent actor, shuffled sequences of ``memory.sequence_length`` steps of an
        episode slot (the whole rollout if not given)."""
        if not self.recurrent:
            flat = data.reshape(-1)
            size = max(1, self.params["batch_size"] // self.n)  # env-steps per minibatch
            order = torch.randperm(flat.shape[0])
            return (flat[order[i : i + size]] for i in range(0, flat.shape[0], size))
        # rollouts cut into sequences, each run from the memory stored at its first step
        length = self.params["policy_kwargs"]["memory"].get("sequence_length", data.shape[1])
        sequences = data.reshape(data.shape[0], -1, length).reshape(-1, length)
        size = max(1, self.params["batch_size"] // (self.n * length))
        order = torch.randperm(sequences.shape[0])
        return (sequences[order[i : i + size]] for i in range(0, sequences.shape[0], size))

    def update(self, data: TensorDict, progress: float) -> dict[str, float]:
        """GAE over the batch, then ``n_epochs`` passes of minibatch PPO updates."""
        params = self.params
        reward = data.get(("next", PURSUER_GROUP, "reward"))
        if self.reward_normalizer is not None:
            done = data.get(("next", PURSUER_GROUP, "done"))
            data.set(("next", PURSUER_GROUP, "reward"), self.reward_normalizer(reward, done))
        with torch.no_grad():
            self.loss.value_estimator(
                data,
                params=self.loss.critic_network_params,
                target_params=self.loss.target_critic_network_params,
            )
        rate = learning_rate(params["learning_rate"], progress)
        for group in self.optimizer.param_groups:
            group["lr"] = rate
        sums = {"loss_objective": 0.0, "loss_critic": 0.0, "loss_entropy": 0.0}
        updates = 0
        self.actor_module.sequences = self.recurrent  # the loss runs the memory over rollouts
        for _ in range(params["n_epochs"]):
            for minibatch in self.minibatches(data):
                losses = self.loss(minibatch)
                total = sum(losses[key] for key in sums)
                self.optimizer.zero_grad()
                total.backward()
                torch.nn.utils.clip_grad_norm_(self.loss.parameters(), params["max_grad_norm"])
                self.optimizer.step()
                for key in sums:
                    sums[key] += float(losses[key].detach())
                updates += 1
        self.actor_module.sequences = False
        return {key: value / updates for key, value in sums.items()} | {"learning_rate": rate}

    def apply_curriculum(self) -> None:
        """The capture tolerances of the curriculum at the current agent-step."""
        if self.curriculum is None:
            return
        self.env.reconfigure(self.curriculum.configs_at(self.train_configs, self.agent_steps))

    # --- validation and files ------------------------------------------------------------------
    def validate(self, scenarios: list[str], episodes: int) -> list[float]:
        """Deterministic success rate on each validation scenario (validation seeds)."""

        def policy(obs: np.ndarray) -> np.ndarray:
            return mean_actions(self.actor_network, obs)

        rates = []
        for cfg in validation_configs(scenarios, self.params["env_kwargs"]):
            actor = RecurrentActorPolicy(self.actor_network) if self.recurrent else policy
            rates.append(play(cfg, actor, episodes, seed=VALIDATION_SEED).success)
        self.evaluations["timesteps"].append(self.agent_steps)
        self.evaluations["walltime"].append(self.train_seconds)
        self.evaluations["successes"].append(np.concatenate(rates))
        self.evaluations["scenario_successes"].append([float(r.mean()) for r in rates])
        return self.evaluations["scenario_successes"][-1]

    def state_dict(self) -> dict[str, Any]:
        return {
            "actor": self.actor_network.state_dict(),
            "loss": self.loss.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "agent_steps": self.agent_steps,
            "train_seconds": self.train_seconds,
            "evaluations": self.evaluations,
            "torch_rng": torch.get_rng_state(),
            "reward_normalizer": None
            if self.reward_normalizer is None
            else vars(self.reward_normalizer),
        }

    def load_state_dict(self, saved: dict[str, Any]) -> None:
        self.loss.load_state_dict(saved["loss"])
        self.optimizer.load_state_dict(saved["optimizer"])
        self.agent_steps = int(saved["agent_steps"])
        self.train_seconds = float(saved["train_seconds"])
        self.evaluations = saved["evaluations"]
        torch.set_rng_state(saved["torch_rng"])
        if self.reward_normalizer is not None and saved.get("reward_normalizer"):
            vars(self.reward_normalizer).update(saved["reward_normalizer"])

    def record(self, args, seconds: float, steps: int) -> dict[str, Any]:
        return {
            "args": dataclasses.asdict(args),
            "config": dataclasses.asdict(self.config),
            "observation_fields": list(obs_fields(self.config)),
            "hyperparams": self.params,
            "obs_size": int(self.obs_size),
            "timesteps": self.agent_steps,
            "train_configs": len(self.train_configs),
            "train_seconds": self.train_seconds,
            "agent_steps_per_s": steps / max(seconds, 1e-9),
            "machine": f"{platform.machine()}, Python {platform.python_version()}, "
            f"torch {torch.__version__}, torchrl {torchrl.__version__}, threads {args.threads}",
        }


def train(args) -> Path:
    """Train (or, with ``args.resume``, continue) one MAPPO or IPPO run; returns its folder.

    ``args`` is ``hunting_env.training.train.Args`` (``--backend torchrl``)."""
    from torch.utils.tensorboard import SummaryWriter
    from tqdm import tqdm

    from hunting_env.training.recipes.arguments import run_dir

    section = load_settings(args.algo, args.recipe_section, args.hyperparams)
    params = with_changes(section, args.changes)
    torch.set_num_threads(args.threads)
    out = run_dir(args)
    trainer = Trainer(args, params)
    out.mkdir(parents=True, exist_ok=True)  # once everything is checked
    if args.resume:
        checkpoint = last_checkpoint(out)
        if checkpoint is None:
            raise ValueError(f"--resume: no checkpoint in {out / 'checkpoints'}")
        try:
            saved = torch.load(checkpoint, map_location="cpu", weights_only=False)
            trainer.load_state_dict(saved)
        except Exception as exc:  # truncated or foreign: torch fails in many ways
            raise CheckpointError(f"--resume: {checkpoint} cannot be loaded ({exc})") from None
        print(f"resuming from {checkpoint} at {trainer.agent_steps} agent-steps")
    per_iteration = trainer.env.batch_size[0] * params["n_steps"] * trainer.n
    requested = args.timesteps or params["n_timesteps"]
    total = whole_rollouts(requested, per_iteration, trainer.agent_steps)
    announce_rounding(requested, total, per_iteration)
    eval_every = max(args.eval_freq or total // 20, per_iteration)
    save_every = max(total // max(args.checkpoints, 1), per_iteration)
    scenarios = params["validation"] or [args.scenario]
    writer = SummaryWriter(str(out / "tb"))
    bar = tqdm(total=total, initial=trainer.agent_steps, disable=not args.progress_bar)
    start, start_steps = time.perf_counter(), trainer.agent_steps
    clock = trainer.train_seconds
    while trainer.agent_steps < total:
        trainer.apply_curriculum()
        data = trainer.collect()
        done = data.get(("next", "done")).squeeze(-1)
        success = data.get(("next", "terminated")).squeeze(-1)
        logs = trainer.update(data, trainer.agent_steps / total)
        before = trainer.agent_steps
        trainer.agent_steps += per_iteration
        trainer.train_seconds = clock + time.perf_counter() - start
        finished = int(done.sum())
        if finished:
            logs["capture_rate"] = float(success.sum()) / finished
        logs["reward"] = float(data.get(("next", PURSUER_GROUP, "reward")).mean())
        for key, value in logs.items():
            writer.add_scalar(f"train/{key}", value, trainer.agent_steps)
        bar.update(per_iteration)
        if trainer.agent_steps // eval_every > before // eval_every or trainer.agent_steps >= total:
            rates = trainer.validate(scenarios, args.eval_episodes)
            for name, rate in zip(scenarios, rates):
                writer.add_scalar(f"eval/success_{name}", rate, trainer.agent_steps)
            writer.add_scalar("eval/success", float(np.mean(rates)), trainer.agent_steps)
            save_evaluations(trainer, out / "eval" / "evaluations.npz", scenarios)
        if trainer.agent_steps // save_every > before // save_every:
            save_checkpoint(trainer, out, args.checkpoints)
    bar.close()
    writer.close()
    seconds = time.perf_counter() - start
    save_checkpoint(trainer, out, args.checkpoints)  # the end too, for --resume
    partial = out / "model.part"
    torch.save({"actor": trainer.actor_network.state_dict()}, partial)
    partial.replace(out / "model.pt")
    record = trainer.record(args, seconds, trainer.agent_steps - start_steps)
    write_text(out / "run.json", json.dumps(record, indent=2, default=str))
    print(
        f"trained {trainer.agent_steps - start_steps} agent-steps in {seconds:.0f} s "
        f"({record['agent_steps_per_s']:,.0f}/s); wrote {out}"
    )
    return out


__all__ = [
    "ReturnNormalizer",
    "Trainer",
    "last_checkpoint",
    "learning_rate",
    "load_settings",
    "train",
]
