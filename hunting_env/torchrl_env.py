"""Kept for 0.3 code: the TorchRL environment lives in :mod:`hunting_env.envs.torchrl_env`."""

from hunting_env.envs.torchrl_env import HuntingTorchRLEnv

__all__ = ["HuntingTorchRLEnv"]
