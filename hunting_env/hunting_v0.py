"""Version 0 of the hunting environment, in PettingZoo's module layout.

``from hunting_env import hunting_v0; env = hunting_v0.parallel_env()``. A later change that
alters the dynamics, observations or rewards gets a new module (``hunting_v1``), so results
stay comparable.
"""

from hunting_env.envs.constructors import env, parallel_env, raw_env

__all__ = ["env", "parallel_env", "raw_env"]
