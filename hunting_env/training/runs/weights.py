"""What the policies of the torch-based runs (TorchRL's, BenchMARL's and RLlib's) share: loading an
actor's saved weights, checking the observations they are given against the run's size, and the
exported actor's MLP (:func:`actor_mlp`), the format in which BenchMARL's and RLlib's runs write
their actor so that it plays without either library."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from hunting_env.baselines.decode import check_observations
from hunting_env.training.runs.record import CheckpointError

ACTIVATIONS = {"tanh": nn.Tanh, "relu": nn.ReLU}
"""The hidden activations a run record may name (BenchMARL's MLP defaults to tanh)."""
SQUASHES = {"tanh": torch.tanh, "clip": lambda location: location.clamp(-1.0, 1.0)}
"""How a run's Gaussian location becomes its deterministic action."""


def layer_widths(value: Any, where: str) -> list[int]:
    """A record's hidden layers: a list of integers >= 1; ``CheckpointError`` naming
    ``where`` otherwise (a damaged or hand-edited ``run.json``)."""
    if not isinstance(value, list) or not all(
        isinstance(w, int) and not isinstance(w, bool) and w >= 1 for w in value
    ):
        raise CheckpointError(f"{where} is {value!r}; allowed: a list of layer widths >= 1")
    return value


def choice(value: Any, allowed, where: str) -> Any:
    """``value`` if it is one of ``allowed``; ``CheckpointError`` naming ``where`` otherwise."""
    if not isinstance(value, str) or value not in allowed:
        raise CheckpointError(f"{where} is {value!r}; allowed: {', '.join(map(repr, allowed))}")
    return value


def positive_integer(value: Any, where: str) -> int:
    """``value`` if it is an integer >= 1; ``CheckpointError`` naming ``where`` otherwise."""
    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
        raise CheckpointError(f"{where} is {value!r}; allowed: an integer >= 1")
    return value


def actor_mlp(obs_size: int, network: dict[str, Any]) -> nn.Sequential:
    """The actor's MLP, ``(..., obs_size)`` to ``(..., 4)``: the Gaussian's location (the first
    two) and its scale parameters, in the layer order of BenchMARL's MLP."""
    layers: list[nn.Module] = []
    width = obs_size
    for cells in network["num_cells"]:
        layers += [nn.Linear(width, int(cells)), ACTIVATIONS[network["activation"]]()]
        width = int(cells)
    layers.append(nn.Linear(width, 4))
    return nn.Sequential(*layers)


def shared_mlp_actor(mlp: nn.Module, obs_size: int, network: dict[str, Any]) -> nn.Sequential:
    """TorchRL's ``MultiAgentMLP`` with one set of weights for every agent (``share_params``), as
    BenchMARL's and TorchRL's tutorial actors build it, copied into :func:`actor_mlp`'s layout:
    its parameters are ``params.<layer>.weight`` and ``params.<layer>.bias`` in the same order."""
    if not getattr(mlp, "share_params", False):
        raise ValueError("exporting an actor needs one MLP shared by the agents (share_params)")
    actor = actor_mlp(obs_size, network)
    weights = {
        name.removeprefix("params."): p.detach().clone() for name, p in mlp.named_parameters()
    }
    actor.load_state_dict(weights)
    return actor


def load_actor(network: nn.Module, model_path: Path) -> nn.Module:
    """``network`` with the weights of ``model_path``'s ``"actor"`` entry, in evaluation mode;
    ``CheckpointError`` naming the file where they cannot be read or do not fit."""
    try:
        saved = torch.load(model_path, map_location="cpu", weights_only=True)
        network.load_state_dict(saved["actor"])
    except Exception as exc:  # a truncated or foreign file fails in many ways inside torch
        raise CheckpointError(f"{model_path} cannot be loaded: {exc}") from None
    return network.eval()


def run_observations(obs: np.ndarray, obs_size: int, run: Path, obs_version: int) -> np.ndarray:
    """``obs`` as float32 ``(..., obs_size)``; a ``ValueError`` that names the run's size and
    observation version for another size, or for NaN."""
    obs = check_observations(obs, sizes={obs_size}).astype(np.float32)
    if obs.shape[-1] != obs_size:
        raise ValueError(
            f"{run} was trained on observations of size {obs_size} (observation version "
            f"{obs_version}); got {obs.shape[-1]}: make the task with obs_version={obs_version}"
        )
    return obs
