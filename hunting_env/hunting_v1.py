"""Version 1 of the hunting environment, in PettingZoo's module layout.

``from hunting_env import hunting_v1; env = hunting_v1.parallel_env()``. Version 1 differs from
version 0 in the observation only: the twelve fields of version 0, in their places, followed by
the prey's turn rate, its heading relative to the line of sight, fine-scale formation errors and
the pursuer's velocity across and along the line of sight (``hunting_env.observe.observation``). The
dynamics, rewards and episode ends are those of version 0. Every constructor here passes
``obs_version=1`` unless told otherwise.
"""

from __future__ import annotations

from typing import Any

from hunting_env.envs import constructors
from hunting_env.envs.parallel_env import HuntingParallelEnv

OBS_VERSION = 1


def parallel_env(**kwargs: Any) -> HuntingParallelEnv:
    """The native parallel environment with the version-1 observation."""
    return constructors.parallel_env(**{"obs_version": OBS_VERSION, **kwargs})


def env(**kwargs: Any):
    """The AEC form (``parallel_to_aec``) with the version-1 observation."""
    return constructors.env(**{"obs_version": OBS_VERSION, **kwargs})


raw_env = env
"""PettingZoo modules export ``raw_env``; here it is the AEC form itself."""

__all__ = ["env", "parallel_env", "raw_env"]
