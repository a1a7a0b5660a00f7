"""Version 0 of the hunting environment, in PettingZoo's module layout.

``from hunting_env import hunting_v0; env = hunting_v0.parallel_env()``: the observation of
``obs_version=0`` and the reward of ``reward_version=1``, as in release 0.1.0, bit for bit. A
later change that alters the dynamics, observations or rewards gets a new module
(``hunting_v1``, ``hunting_v2``), so results stay comparable.
"""

from hunting_env.envs.constructors import versioned

parallel_env, env = versioned(0)
raw_env = env
"""PettingZoo modules export ``raw_env``; here it is the AEC form itself."""

__all__ = ["env", "parallel_env", "raw_env"]
