"""Constructors in PettingZoo's conventions: ``parallel_env`` (native) and ``env`` (AEC)."""

from __future__ import annotations

from typing import Any

from pettingzoo.utils.conversions import parallel_to_aec

from hunting_env.parallel_env import HuntingParallelEnv


def parallel_env(**kwargs: Any) -> HuntingParallelEnv:
    """The native parallel environment; keyword arguments as :class:`HuntingParallelEnv`."""
    return HuntingParallelEnv(**kwargs)


def env(**kwargs: Any):
    """The AEC form, derived with ``parallel_to_aec`` (which adds order enforcement)."""
    return parallel_to_aec(HuntingParallelEnv(**kwargs))


raw_env = env
"""PettingZoo modules export ``raw_env``; here it is the AEC form itself."""


PETTINGZOO_ID = "hunting_env/Hunting-v0"
"""The id under which ``pettingzoo.make`` finds the environment (PettingZoo 1.27 and later)."""


def register_pettingzoo() -> bool:
    """Register both forms with PettingZoo's registry when it has one (1.27+); on older
    PettingZoo versions there is nothing to register with and this returns ``False``."""
    import pettingzoo

    register = getattr(pettingzoo, "register", None)
    registry = getattr(pettingzoo, "parallel_registry", None)
    if register is None or registry is None:
        return False
    if PETTINGZOO_ID not in registry:
        register("parallel", id=PETTINGZOO_ID, entry_point="hunting_env.envs:parallel_env")
        register("aec", id=PETTINGZOO_ID, entry_point="hunting_env.envs:env")
    return True
