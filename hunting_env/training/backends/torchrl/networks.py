"""The networks that the actors of MAPPO and IPPO are built from (``backends/torchrl/models.py``,
``backends/torchrl/memory.py``): SB3's initialisation and the MLP head to a Gaussian's mean and
scale."""

from __future__ import annotations

from typing import Any

from tensordict.nn import AddStateIndependentNormalScale
from torch import nn
from torchrl.modules import MLP

ACTIVATIONS = {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU}


def initialise(mlp: nn.Module, output_gain: float) -> nn.Module:
    """SB3's initialisation of its actor-critic: orthogonal weights with gain sqrt(2) in the
    hidden layers and ``output_gain`` in the last (0.01 for the action mean, so that the first
    policy acts near zero and explores by its noise; 1 for a value), and zero biases. Andrychowicz
    et al. (2021, "What matters in on-policy RL") found the small last layer among the choices
    that matter most for PPO; without it, MAPPO and IPPO here learned the bearing more slowly."""
    layers = [m for m in mlp.modules() if isinstance(m, nn.Linear)]
    for k, layer in enumerate(layers):
        nn.init.orthogonal_(layer.weight, gain=output_gain if k == len(layers) - 1 else 2**0.5)
        nn.init.zeros_(layer.bias)
    return mlp


def actor_network(obs_size: int, net: dict[str, Any]) -> nn.Sequential:
    """Observation ``(..., obs_size)`` to the Gaussian's mean and standard deviation."""
    mlp = MLP(
        in_features=obs_size,
        out_features=2,
        num_cells=list(net["net_arch"]),
        activation_class=ACTIVATIONS[net["activation_fn"]],
    )
    return nn.Sequential(
        initialise(mlp, output_gain=0.01),
        AddStateIndependentNormalScale(2, init_value=float(net["log_std_init"])),
    )


__all__ = ["ACTIVATIONS", "actor_network", "initialise"]
