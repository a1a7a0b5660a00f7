"""The settings of a MAPPO or IPPO run (``backends/torchrl/train.py``): its hyperparameter section,
checked, the learning-rate schedule and SB3's reward normalisation."""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from hunting_env.training.recipes.hyperparams import HyperparamError, load_hyperparams

VALIDATION_SEED = 2_000_000
TRAINING_KEYS = {
    "n_steps": int,
    "batch_size": int,
    "n_epochs": int,
    "gamma": float,
    "gae_lambda": float,
    "clip_range": float,
    "ent_coef": float,
    "vf_coef": float,
    "max_grad_norm": float,
}
"""The algorithm's settings in a MAPPO or IPPO hyperparameter section, with their types."""
NETWORK_KEYS = {"net_arch", "activation_fn", "log_std_init", "memory"}
CELLS = ("gru", "lstm")
"""The recurrent cells of an actor with memory (``backends/torchrl/memory.py``)."""


def load_settings(algo: str, scenario: str, path: str | None) -> dict[str, Any]:
    """The hyperparameter section, checked: every key of :data:`TRAINING_KEYS`, no unknown one,
    and no ``n_pursuers`` in the mixture."""
    params = load_hyperparams(algo, scenario, path or None)
    where = f"{path or f'hyperparams/{algo}.yml'} [{scenario}]"
    known = set(TRAINING_KEYS) | {"learning_rate", "n_timesteps", "n_envs", "normalize"}
    known |= {"policy_kwargs", "env_kwargs", "mixture", "validation", "stages"}
    unknown = sorted(set(params) - known - {"tolerance_curriculum", "policy"})
    if unknown:
        raise HyperparamError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(known)}")
    for key, kind in TRAINING_KEYS.items():
        value = params.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
            raise HyperparamError(f"{where} {key}={value!r}; allowed: a number >= 0")
        params[key] = kind(value)
    if "n_pursuers" in params["mixture"]:
        raise HyperparamError(
            f"{where} mixture.n_pursuers: a {algo} run trains one team size (the centralised "
            "critic's input has one size); set n_pursuers in env_kwargs"
        )
    net = params["policy_kwargs"]
    if not {"net_arch", "activation_fn", "log_std_init"} <= set(net) <= NETWORK_KEYS:
        raise HyperparamError(
            f"{where} policy_kwargs={net!r}; allowed: net_arch, activation_fn and log_std_init, "
            "and memory (optional)"
        )
    if "memory" in net:
        check_memory(net["memory"], where, params["n_steps"])
    return params


def check_memory(memory: Any, where: str, n_steps: int) -> None:
    """``policy_kwargs.memory``: ``{cell: gru | lstm, hidden_size: int >= 1}`` and, optionally,
    ``sequence_length``, a divisor of ``n_steps`` (the loss's sequences; ``n_steps`` if not
    given)."""

    def whole(value: Any) -> bool:
        return isinstance(value, int) and not isinstance(value, bool) and value >= 1

    if (
        not isinstance(memory, dict)
        or not {"cell", "hidden_size"} <= set(memory) <= {"cell", "hidden_size", "sequence_length"}
        or memory["cell"] not in CELLS
        or not whole(memory["hidden_size"])
        or not whole(memory.get("sequence_length", n_steps))
        or n_steps % memory.get("sequence_length", n_steps)
    ):
        raise HyperparamError(
            f"{where} policy_kwargs.memory={memory!r}; allowed: {{cell: one of {list(CELLS)}, "
            f"hidden_size: an integer >= 1, sequence_length (optional): a divisor of n_steps "
            f"({n_steps})}}"
        )


class ReturnNormalizer:
    """Rewards divided by the running standard deviation of the discounted return, and clipped
    to +-10: what SB3's ``VecNormalize(norm_reward=True)`` does (with its ``RunningMeanStd``),
    for rewards ``(B, T, n, 1)`` with the time axis second. The return of each pursuer of each
    episode slot is carried from one batch to the next and restarts after an episode's end."""

    def __init__(self, gamma: float, clip: float = 10.0) -> None:
        from stable_baselines3.common.running_mean_std import RunningMeanStd

        self.gamma, self.clip = float(gamma), clip
        self.statistics = RunningMeanStd(shape=())
        self.returns: np.ndarray | None = None

    def __call__(self, rewards: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        raw, ends = rewards.numpy().astype(np.float64), done.numpy()
        if self.returns is None:
            self.returns = np.zeros(raw.shape[:1] + raw.shape[2:])
        for t in range(raw.shape[1]):
            self.returns = self.returns * self.gamma + raw[:, t]
            self.statistics.update(self.returns.reshape(-1))
            self.returns[ends[:, t]] = 0.0
        scaled = raw / np.sqrt(self.statistics.var + 1e-8)
        return torch.from_numpy(np.clip(scaled, -self.clip, self.clip).astype(np.float32))


def learning_rate(setting: Any, progress: float) -> float:
    """The learning rate at ``progress`` (0 at the start of the run, 1 at its end)."""
    if isinstance(setting, dict):
        return setting["initial"] + (setting["final"] - setting["initial"]) * min(progress, 1.0)
    return float(setting)


__all__ = [
    "CELLS",
    "TRAINING_KEYS",
    "VALIDATION_SEED",
    "ReturnNormalizer",
    "learning_rate",
    "load_settings",
]
