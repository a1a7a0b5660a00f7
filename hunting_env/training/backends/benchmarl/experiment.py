"""How a BenchMARL experiment on hunting-env is set up: its settings, the tolerance curriculum as a
BenchMARL callback, and the trained policy as a batched policy.

What :class:`Settings` changes are the knobs BenchMARL itself exposes (its experiment's batch
shapes and learning rate, its model's layers, its algorithm's entropy coefficient and GAE
lambda), what the task controls (the reward scale and the capture tolerances during training),
and one thing BenchMARL 1.5 hard-codes: its PPO loss does not normalise the advantages, which
:class:`NormalizedAdvantage` turns on and changes nothing else. Each is off by default, so
``Settings()`` is BenchMARL's own configuration; docs/marl.md, "BenchMARL", says what each did.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from benchmarl.algorithms import (
    Ippo,
    IppoConfig,
    MaddpgConfig,
    Mappo,
    MappoConfig,
    MasacConfig,
)
from benchmarl.experiment.callback import Callback

from hunting_env.envs.torchrl_env import PURSUER_GROUP, HuntingTorchRLEnv
from hunting_env.training.recipes.curriculum import ToleranceCurriculum
from hunting_env.training.runs.atomic import save_with
from hunting_env.training.runs.weights import ACTIVATIONS, shared_mlp_actor

ON_POLICY = ("mappo", "ippo")


@dataclass(frozen=True)
class Settings:
    """What a run changes from BenchMARL's defaults (``None``: BenchMARL's own).

    Attributes:
        recipe: the batch shapes, learning rate and 64 x 64 tanh network of
            ``hunting_env/training/recipes/hyperparams/mappo.yml`` (:func:`recipe_settings`).
        reward_scale: a factor on the pursuers' rewards (the task's ``reward_scale``).
        entropy_coef: the on-policy algorithms' entropy bonus (BenchMARL: 0).
        lmbda: the on-policy algorithms' GAE lambda (BenchMARL: 0.9).
        tanh_normal: whether the on-policy actors' Gaussian is squashed by tanh into the action
            bounds (BenchMARL: yes); without, the environment clips its actions to them, as in
            ``mappo.yml``.
        scale_mapping: how the on-policy actors map their output to the Gaussian's scale, e.g.
            ``"biased_softplus_0.5"`` for an initial scale of 0.5 (BenchMARL:
            ``"biased_softplus_1.0"``; ``mappo.yml``'s actor starts at exp(-0.5) = 0.61).
        curriculum: the capture tolerances during training, as ``mappo.yml``'s
            ``tolerance_curriculum`` (:class:`ToleranceCurriculumCallback`).
        normalize_advantage: whether the on-policy losses standardise each minibatch's
            advantages, as ``mappo.yml`` and SB3 do (BenchMARL: no, and no option;
            :class:`NormalizedAdvantage`).
    """

    recipe: bool = False
    reward_scale: float | None = None
    entropy_coef: float | None = None
    lmbda: float | None = None
    tanh_normal: bool | None = None
    scale_mapping: str | None = None
    curriculum: ToleranceCurriculum | None = None
    normalize_advantage: bool = False

    def record(self) -> dict[str, Any]:
        """The settings as a run record stores them."""
        fields = dataclasses.asdict(self)
        fields["settings"] = "recipe" if self.recipe else "benchmarl defaults"
        del fields["recipe"]
        return fields


class NormalizedAdvantage:
    """A BenchMARL PPO algorithm whose loss standardises the advantages of each minibatch
    (``ClipPPOLoss.normalize_advantage``): BenchMARL 1.5's MAPPO and IPPO build the loss with
    ``normalize_advantage=False`` and expose no option, so this sets the flag on the loss they
    build. Mixed in before :class:`benchmarl.algorithms.Mappo` or ``Ippo``."""

    def _get_loss(self, group, policy_for_loss, continuous):
        loss, delay_value = super()._get_loss(group, policy_for_loss, continuous)
        loss.normalize_advantage = True
        # over the batch and the agents together, as mappo.yml's loss (the last axis has size 1)
        loss.normalize_advantage_exclude_dims = (-1,)
        return loss, delay_value


class NormalizedMappo(NormalizedAdvantage, Mappo):
    """BenchMARL's MAPPO with standardised advantages."""


class NormalizedIppo(NormalizedAdvantage, Ippo):
    """BenchMARL's IPPO with standardised advantages."""


@dataclass
class NormalizedMappoConfig(MappoConfig):
    """:class:`benchmarl.algorithms.MappoConfig` for :class:`NormalizedMappo`."""

    @staticmethod
    def associated_class():
        return NormalizedMappo


@dataclass
class NormalizedIppoConfig(IppoConfig):
    """:class:`benchmarl.algorithms.IppoConfig` for :class:`NormalizedIppo`."""

    @staticmethod
    def associated_class():
        return NormalizedIppo


NORMALIZED = {"mappo": NormalizedMappoConfig, "ippo": NormalizedIppoConfig}


def algorithm_config(name: str, settings: Settings = Settings()):
    """BenchMARL's own configuration of an algorithm (its YAML defaults), with the settings'
    entropy bonus, GAE lambda, squashing, scale mapping and advantage normalisation for MAPPO
    and IPPO."""
    configs = {"mappo": MappoConfig, "ippo": IppoConfig, "masac": MasacConfig}
    configs["maddpg"] = MaddpgConfig
    config = configs[name].get_from_yaml()
    if name in ON_POLICY:
        changes = {
            "entropy_coef": settings.entropy_coef,
            "lmbda": settings.lmbda,
            "scale_mapping": settings.scale_mapping,
            "use_tanh_normal": settings.tanh_normal,
        }
        config = dataclasses.replace(config, **{k: v for k, v in changes.items() if v is not None})
        if settings.normalize_advantage:
            fields = dataclasses.fields(config)
            config = NORMALIZED[name](**{f.name: getattr(config, f.name) for f in fields})
    return config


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
    """The experiment settings of ``hunting_env/training/recipes/hyperparams/mappo.yml`` in
    BenchMARL's terms (a frame is one step of one episode, three agent-steps): 96 episodes x 256
    steps per batch (73,728 agent-steps), minibatches of 1,365 frames (4,096 agent-steps), 5 passes
    over the batch, learning rate 3e-4. BenchMARL's defaults (6,000 frames per batch, 45 passes of
    400) take about 29 s per batch on one core of the development machine, 675 updates per 18,000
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


class ToleranceCurriculumCallback(Callback):
    """Sets the capture tolerances of the training environment (the collector's, not the
    evaluation's) from a :class:`ToleranceCurriculum` before every batch, by the agent-steps
    collected so far, as the TorchRL recipes do
    (``hunting_env/training/backends/torchrl/train.py``).

    Args:
        curriculum: the schedule, in agent-steps.
        n_agents: agent-steps per BenchMARL frame (the team size).
    """

    def __init__(self, curriculum: ToleranceCurriculum, n_agents: int) -> None:
        super().__init__()
        self.curriculum = curriculum
        self.n_agents = n_agents
        self.env: HuntingTorchRLEnv | None = None
        self.base: list = []

    def on_setup(self) -> None:
        env = self.experiment.collector.env
        while not isinstance(env, HuntingTorchRLEnv):  # below BenchMARL's transforms
            env = env.base_env
        self.env, self.base = env, list(env.configs)
        self.apply(0)

    def on_batch_collected(self, batch) -> None:
        self.apply(self.experiment.total_frames * self.n_agents)

    def apply(self, agent_steps: int) -> None:
        """The task's own tolerances scaled for ``agent_steps``."""
        self.env.reconfigure(self.curriculum.configs_at(self.base, agent_steps))


def batched_policy(policy):
    """A BenchMARL policy as a batched policy: observations ``(B, n, d)`` to actions, its
    deterministic ones (the mode of its distribution)."""
    from tensordict import TensorDict
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    def act(obs: np.ndarray) -> np.ndarray:
        obs = torch.as_tensor(np.array(obs, dtype=np.float32))  # a copy: obs may be read-only
        td = TensorDict({PURSUER_GROUP: {"observation": obs}}, batch_size=obs.shape[:1])
        with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
            actions = policy(td).get((PURSUER_GROUP, "action"))
        return actions.clamp(-1.0, 1.0).numpy()

    return act


def export_actor(
    policy, model, obs_size: int, path: Path, squash: str = "tanh"
) -> dict[str, Any] | None:
    """Write the actor's shared MLP as plain torch weights (``{"actor": state_dict}`` of
    ``runs.weights.actor_mlp``) at ``path``, so that the run plays without BenchMARL; returns
    the run record's ``network`` section. ``model`` is the run's ``MlpConfig``; ``squash`` how
    the Gaussian's location becomes the action (``"tanh"`` or ``"clip"``). Only a Gaussian
    actor (MAPPO, IPPO, MASAC: a location and a scale per action) is exported; for another
    (MADDPG's deterministic one) nothing is written and the section is ``None``."""
    from torchrl.modules import MultiAgentMLP

    mlp = next(m for m in policy.modules() if isinstance(m, MultiAgentMLP))
    if mlp.n_agent_outputs != 4:
        return None
    if not mlp.share_params:
        raise ValueError("exporting an actor needs share_policy_params=True (one MLP for all)")
    names = {cls: name for name, cls in ACTIVATIONS.items()}
    network = {
        "num_cells": list(model.num_cells),
        "activation": names[model.activation_class],
        "squash": squash,
    }
    actor = shared_mlp_actor(mlp, obs_size, network)
    save_with(lambda f: torch.save({"actor": actor.state_dict()}, f), path)
    return network
