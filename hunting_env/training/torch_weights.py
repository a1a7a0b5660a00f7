"""What the policies of the torch-based runs (TorchRL's and BenchMARL's) share: loading an actor's
saved weights, and checking the observations they are given against the run's size."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch import nn

from hunting_env.baselines.decode import check_observations
from hunting_env.training.run_record import CheckpointError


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
