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
