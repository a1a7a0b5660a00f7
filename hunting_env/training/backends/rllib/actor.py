"""An RLlib PPO run's shared pursuer module as plain torch weights, playable without Ray.

RLlib lives in a virtual environment of its own (``ray[rllib]`` pins gymnasium 1.2.2), so a run of
``backends/rllib/train.py`` writes its actor the way BenchMARL's runs do
(``backends/benchmarl/policy.py``): ``model.pt`` holds ``{"actor": state_dict}`` of the MLP that
:func:`hunting_env.training.runs.weights.actor_mlp` builds, and ``run.json`` names the network
(``"network"``), the observation it reads and the backend ``"rllib"``. The benchmark and the
evaluation then play it like any other run (``hunting-env benchmark --learned NAME=GLOB``).

RLlib's default PPO module on a ``Box`` action is an MLP encoder (``fcnet_hiddens``,
``fcnet_activation``) followed by the head ``pi``, one linear layer to the Gaussian's means and
log-scales (two each). Its deterministic action is the mean, which RLlib clips to the action space
before the environment sees it: the record's squash is ``"clip"``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import torch
from torch import nn

from hunting_env.observe.observation import obs_dim
from hunting_env.training.runs.record import playable_record
from hunting_env.training.runs.weights import actor_mlp


def actor_layers(module: nn.Module) -> list[nn.Linear]:
    """The linear layers from observation to the Gaussian's parameters, in order: the actor's
    encoder (its own, or the one it shares with the critic) and then ``pi``."""
    encoder = module.encoder
    actor = getattr(encoder, "actor_encoder", None) or encoder.encoder
    layers = [m for part in (actor, module.pi) for m in part.modules() if isinstance(m, nn.Linear)]
    if not layers or layers[-1].out_features != 4:
        raise ValueError(
            f"expected an actor ending in 4 outputs (two means, two log-scales); got "
            f"{[layer.out_features for layer in layers]}"
        )
    return layers


def export_actor(module: nn.Module, hidden: list[int], obs_size: int, path: Path) -> dict[str, Any]:
    """Write ``module``'s actor to ``path`` as :func:`actor_mlp`'s weights and return the
    ``network`` entry of the run's record. The copy is checked against the module itself on
    random observations, so a change in RLlib's layout fails here, not in a benchmark."""
    network = {"num_cells": list(hidden), "activation": "tanh", "squash": "clip"}
    mlp = actor_mlp(obs_size, network)
    copies = [layer for layer in mlp if isinstance(layer, nn.Linear)]
    originals = actor_layers(module)
    if [tuple(c.weight.shape) for c in copies] != [tuple(o.weight.shape) for o in originals]:
        raise ValueError(
            f"RLlib's actor has layers {[tuple(o.weight.shape) for o in originals]}; "
            f"expected {[tuple(c.weight.shape) for c in copies]}"
        )
    with torch.no_grad():
        for copy, original in zip(copies, originals):
            copy.weight.copy_(original.weight)
            copy.bias.copy_(original.bias)
        obs = torch.randn(16, obs_size)
        expected = module.forward_inference({"obs": obs})["action_dist_inputs"]
        if not torch.allclose(mlp(obs), expected, atol=1e-5):
            raise ValueError("the exported actor does not reproduce RLlib's module")
    torch.save({"actor": mlp.state_dict()}, path)
    return network


def write_pursuers_run(module, args, cfg, history: list[dict], seconds: float, out: Path) -> None:
    """The shared pursuer module as a run the package plays without Ray (this module):
    ``model.pt`` and ``run.json`` in ``out``."""
    obs_size = obs_dim(cfg)
    network = export_actor(module, args.hidden, obs_size, out / "model.pt")
    env_steps = history[-1]["env_steps"]
    record = {
        "algo": "ppo",
        "seed": args.seed,
        "env_steps": env_steps,
        "agent_steps": env_steps * cfg.n_pursuers,
        "train_seconds": seconds,
        "settings": {k: v for k, v in vars(args).items() if k not in ("address", "out")},
        # what playing the exported actor needs (hunting_env.training.runs.record)
        **playable_record(cfg, "ppo", args.seed, args.scenario, "rllib"),
        "network": network,
    }
    (out / "run.json").write_text(json.dumps(record, indent=2, default=str))


__all__ = ["actor_layers", "export_actor", "write_pursuers_run"]
