"""Kept for 0.3 code: the Stable-Baselines3 ``VecEnv`` lives in :mod:`hunting_env.envs.vec_env`."""

from hunting_env.envs.vec_env import HuntingVecEnv

__all__ = ["HuntingVecEnv"]
