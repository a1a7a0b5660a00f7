"""The networks of MAPPO and IPPO (``backends/torchrl/train.py``) and a trained run as a policy.

Both algorithms share the actor: one MLP, the same for every pursuer (parameter sharing), on the
pursuer's own observation, giving the mean of a Gaussian over the normalised action with a
learned, state-independent standard deviation (as SB3's PPO, so the two backends' policies are
alike). They differ in the critic:

* MAPPO: a centralised critic on the environment's global ``state`` (every pursuer's observation
  and the prey's turn rate), with one value per pursuer;
* IPPO: a decentralised critic, one MLP shared by the pursuers, on each pursuer's own observation.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.modules import MLP, IndependentNormal, ProbabilisticActor

from hunting_env.envs.torchrl_env import PURSUER_GROUP
from hunting_env.training.backends.torchrl.memory import RecurrentActorNetwork, RecurrentActorPolicy
from hunting_env.training.backends.torchrl.networks import ACTIVATIONS, actor_network, initialise
from hunting_env.training.runs.record import (
    CheckpointError,
    check_model_inputs,
    read_record,
    run_files,
)
from hunting_env.training.runs.weights import (
    choice,
    layer_widths,
    load_actor,
    positive_integer,
    run_observations,
)

TORCHRL_ALGOS = ("mappo", "ippo")
OBSERVATION = (PURSUER_GROUP, "observation")
ACTION = (PURSUER_GROUP, "action")
VALUE = (PURSUER_GROUP, "state_value")


def make_actor(obs_size: int, net: dict[str, Any]) -> ProbabilisticActor:
    """The shared actor as a TorchRL module reading ``("pursuer", "observation")`` and writing
    ``("pursuer", "action")`` and its log-probability."""
    module = TensorDictModule(
        actor_network(obs_size, net),
        in_keys=[OBSERVATION],
        out_keys=[(PURSUER_GROUP, "loc"), (PURSUER_GROUP, "scale")],
    )
    return ProbabilisticActor(
        module,
        in_keys={"loc": (PURSUER_GROUP, "loc"), "scale": (PURSUER_GROUP, "scale")},
        out_keys=[ACTION],
        distribution_class=IndependentNormal,
        return_log_prob=True,
    )


def make_critic(
    algo: str, obs_size: int, state_size: int, n_pursuers: int, net: dict[str, Any]
) -> TensorDictModule:
    """MAPPO's centralised critic (``state`` to one value per pursuer) or IPPO's shared
    decentralised one (each pursuer's observation to its value), writing
    ``("pursuer", "state_value")`` of shape ``(..., n, 1)``."""
    cells, activation = list(net["net_arch"]), ACTIVATIONS[net["activation_fn"]]
    if algo == "mappo":
        mlp = MLP(
            in_features=state_size,
            out_features=n_pursuers,
            num_cells=cells,
            activation_class=activation,
        )
        network = nn.Sequential(initialise(mlp, output_gain=1.0), nn.Unflatten(-1, (n_pursuers, 1)))
        return TensorDictModule(network, in_keys=["state"], out_keys=[VALUE])
    if algo == "ippo":
        network = MLP(
            in_features=obs_size, out_features=1, num_cells=cells, activation_class=activation
        )
        initialise(network, output_gain=1.0)
        return TensorDictModule(network, in_keys=[OBSERVATION], out_keys=[VALUE])
    raise ValueError(f"algo={algo!r} is invalid; allowed: {list(TORCHRL_ALGOS)}")


def mean_actions(network: nn.Module, obs: np.ndarray) -> np.ndarray:
    """The actor network's mean action for observations ``(..., d)``, clipped to ``[-1, 1]``."""
    with torch.no_grad():
        loc, _ = network(torch.from_numpy(np.array(obs, dtype=np.float32)))
    return loc.clamp(-1.0, 1.0).numpy()


MEMORY_CELLS = ("gru", "lstm")


def checked_policy_kwargs(record: dict, record_path: Path) -> dict[str, Any]:
    """The actor's settings of a TorchRL run record (``hyperparams.policy_kwargs``), each
    checked; ``CheckpointError`` naming the field of a damaged or hand-edited ``run.json``."""
    hyperparams = record.get("hyperparams")
    net = hyperparams.get("policy_kwargs") if isinstance(hyperparams, dict) else None
    where = f"{record_path}: hyperparams.policy_kwargs"
    if not isinstance(net, dict):
        raise CheckpointError(f"{where} is {net!r}; expected an object")
    layer_widths(net.get("net_arch"), where + ".net_arch")
    choice(net.get("activation_fn"), ACTIVATIONS, where + ".activation_fn")
    log_std = net.get("log_std_init")
    if isinstance(log_std, bool) or not isinstance(log_std, (int, float)):
        raise CheckpointError(f"{where}.log_std_init is {log_std!r}; allowed: a number")
    if "memory" in net:
        memory = net["memory"]
        if not isinstance(memory, dict):
            raise CheckpointError(
                f"{where}.memory is {memory!r}; allowed: {{cell: gru or lstm, hidden_size: N}}"
            )
        choice(memory.get("cell"), MEMORY_CELLS, where + ".memory.cell")
        positive_integer(memory.get("hidden_size"), where + ".memory.hidden_size")
    return net


class TorchRLPolicy:
    """A trained MAPPO or IPPO run (``hunting-env train --backend torchrl``) as a batched policy:
    observations ``(..., d)`` to normalised actions ``(..., 2)``, the actor's mean (or a sample,
    with ``deterministic=False``), like ``LearnedPolicy``. The actor acts on one pursuer's own
    observation, so the policy plays any team size.

    Args:
        run: a run folder with ``model.pt`` (the actor's weights) and ``run.json``.
        deterministic: act with the mean action.
    """

    side = "pursuers"

    def __init__(self, run: str | Path, deterministic: bool = True) -> None:
        self.run = Path(run)
        record_path, model_path = run_files(self.run, "model.pt")
        record = read_record(record_path)
        self.record = record.raw
        net = checked_policy_kwargs(self.record, record_path)
        self.obs_size = positive_integer(self.record.get("obs_size"), f"{record_path}: obs_size")
        self.algo = record.algo
        check_model_inputs(record, self.obs_size)
        self.network = (
            RecurrentActorNetwork(self.obs_size, net)
            if "memory" in net
            else actor_network(self.obs_size, net)
        )
        load_actor(self.network, model_path)
        self.deterministic = deterministic
        self.name = f"{record.scenario}/{self.run.name}"
        self.obs_version = record.obs_version
        self.observation_settings = record.observation_settings
        self.observation_fields = record.observation_fields
        self._generator = torch.Generator().manual_seed(0)
        self._recurrent = None
        if "memory" in net:  # a policy with memory (baselines.memory's protocol)
            generator = None if deterministic else self._generator
            self._recurrent = RecurrentActorPolicy(self.network, generator)
            self.episodes_started = self._recurrent.episodes_started

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = run_observations(obs, self.obs_size, self.run, self.obs_version)
        if self._recurrent is not None:
            return self._recurrent(obs)
        if self.deterministic:
            return mean_actions(self.network, obs)
        with torch.no_grad():
            loc, scale = self.network(torch.from_numpy(obs))
            loc = loc + scale * torch.randn(loc.shape, generator=self._generator)
        return loc.clamp(-1.0, 1.0).numpy()


__all__ = ["TORCHRL_ALGOS", "TorchRLPolicy", "make_actor", "make_critic", "mean_actions"]
