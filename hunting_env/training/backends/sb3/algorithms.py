"""The SB3 algorithms a run may name (``train --algo``, ``run.json``'s ``algo``): one table for
training and for playing a run."""

from __future__ import annotations

SB3_ALGORITHMS = ("ppo", "sac", "recurrent_ppo")
"""``ppo`` and ``sac`` from Stable-Baselines3; ``recurrent_ppo``, PPO with an LSTM actor and
critic, from sb3-contrib (``RecurrentPPO``)."""

RECURRENT = frozenset({"recurrent_ppo"})
"""The algorithms whose policies remember (an LSTM's state per episode)."""


def algorithm_class(name: str):
    """The SB3 class of the algorithm ``name`` (one of :data:`SB3_ALGORITHMS`)."""
    if name == "recurrent_ppo":
        try:
            from sb3_contrib import RecurrentPPO
        except ImportError:
            raise ImportError(
                "algo 'recurrent_ppo' needs sb3-contrib: pip install 'hunting-env[train]'"
            ) from None
        return RecurrentPPO
    import stable_baselines3 as sb3

    classes = {"ppo": sb3.PPO, "sac": sb3.SAC}
    if name not in classes:
        raise ValueError(f"unknown SB3 algorithm {name!r}; allowed: {list(SB3_ALGORITHMS)}")
    return classes[name]
