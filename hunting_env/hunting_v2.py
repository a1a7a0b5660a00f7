"""Version 2 of the hunting environment, in PettingZoo's module layout.

``from hunting_env import hunting_v2; env = hunting_v2.parallel_env()``. Version 2 differs from
version 1 in the reward only (``reward_version=2``, docs/environments/hunting.md, "Rewards"):
the per-step decrease of each pursuer's formation error (potential-based shaping), a bounded
cost of being away from the slot and a capture reward on the same scale, so that an episode
returns tens rather than thousands and capturing, sooner rather than later, is the optimum at
every discount. The observation is version 1's (``obs_version=1``); the dynamics and the
episode ends are unchanged.
"""

from hunting_env.envs.constructors import versioned

parallel_env, env = versioned(2)
raw_env = env
"""PettingZoo modules export ``raw_env``; here it is the AEC form itself."""

__all__ = ["env", "parallel_env", "raw_env"]
