"""Reading the versioned hyperparameter files of ``training/hyperparams/`` (RL Zoo's layout)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

HYPERPARAMS_DIR = Path(__file__).parent / "hyperparams"
ALGOS = ("ppo", "sac")
ACTIVATIONS = ("tanh", "relu", "elu", "leaky_relu")
RUN_KEYS = {"n_timesteps", "policy", "n_envs", "normalize", "policy_kwargs", "env_kwargs"}


class HyperparamError(ValueError):
    """A hyperparameter file is missing, malformed or names something unknown."""


def load_hyperparams(algo: str, scenario: str, path: str | Path | None = None) -> dict[str, Any]:
    """The section ``scenario`` (or ``default``) of ``path`` (``hyperparams/<algo>.yml``)."""
    import yaml

    if algo not in ALGOS:
        raise HyperparamError(f"unknown algorithm {algo!r}; allowed: {list(ALGOS)}")
    path = Path(path) if path is not None else HYPERPARAMS_DIR / f"{algo}.yml"
    if not path.is_file():
        raise HyperparamError(f"hyperparameter file {path} does not exist")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise HyperparamError(f"hyperparameter file {path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise HyperparamError(f"hyperparameter file {path} must map scenario names to settings")
    section = data.get(scenario, data.get("default"))
    if not isinstance(section, dict):
        raise HyperparamError(f"{path} has no section {scenario!r} and no 'default' section")
    params = dict(section)
    for key in ("n_timesteps", "n_envs"):
        value = params.get(key)
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise HyperparamError(f"{path} [{scenario}] {key}={value!r}; allowed: an integer >= 1")
    for key in ("normalize", "policy_kwargs", "env_kwargs"):
        value = params.setdefault(key, {})
        if key == "normalize" and isinstance(value, bool):
            params[key] = {"norm_obs": value, "norm_reward": value}
        elif not isinstance(value, dict):
            raise HyperparamError(f"{path} [{scenario}] {key} must be a mapping, got {value!r}")
    activation = params["policy_kwargs"].get("activation_fn")
    if activation is not None and activation not in ACTIVATIONS:
        raise HyperparamError(
            f"{path} [{scenario}] activation_fn={activation!r}; allowed: {list(ACTIVATIONS)}"
        )
    return params


def split(params: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """Run settings (RUN_KEYS) and the algorithm's own keyword arguments."""
    run = {k: v for k, v in params.items() if k in RUN_KEYS}
    algo_kwargs = {k: v for k, v in params.items() if k not in RUN_KEYS}
    return run, algo_kwargs


def policy_kwargs(raw: dict[str, Any]) -> dict[str, Any]:
    """``policy_kwargs`` with the activation's name turned into the torch class."""
    import torch.nn as nn

    classes = {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU}
    out = dict(raw)
    if "activation_fn" in out:
        out["activation_fn"] = classes[out["activation_fn"]]
    return out
