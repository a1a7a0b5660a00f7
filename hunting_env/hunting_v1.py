"""Version 1 of the hunting environment, in PettingZoo's module layout.

``from hunting_env import hunting_v1; env = hunting_v1.parallel_env()``. Version 1 differs from
version 0 in the observation only: the twelve fields of version 0, in their places, followed by
the prey's turn rate, its heading relative to the line of sight, fine-scale formation errors and
the pursuer's velocity across and along the line of sight (``hunting_env.observe.observation``).
The dynamics, rewards (``reward_version=1``) and episode ends are those of version 0. Every
constructor here passes ``obs_version=1`` and ``reward_version=1`` unless told otherwise.
"""

from hunting_env.envs.constructors import versioned

OBS_VERSION = 1

parallel_env, env = versioned(1)
raw_env = env
"""PettingZoo modules export ``raw_env``; here it is the AEC form itself."""

__all__ = ["env", "parallel_env", "raw_env"]
