"""Constructors in PettingZoo's conventions: ``parallel_env`` (native) and ``env`` (AEC)."""

from __future__ import annotations

from typing import Any

from pettingzoo.utils.conversions import parallel_to_aec_wrapper
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

from hunting_env.config.suites import get_task
from hunting_env.config.versions import ENV_VERSIONS
from hunting_env.envs.parallel_env import HuntingParallelEnv


def parallel_env(task: str | None = None, **kwargs: Any) -> HuntingParallelEnv:
    """The native parallel environment; keyword arguments as :class:`HuntingParallelEnv`.

    ``task`` names a benchmark task (``hunting_env.config.tasks.TASKS``, e.g.
    ``parallel_env(task="noisy-sensing-x5")``): its configuration, with ``kwargs``' fields
    applied on top."""
    return HuntingParallelEnv(**_with_task(task, kwargs))


def _with_task(task: str | None, kwargs: dict[str, Any]) -> dict[str, Any]:
    if task is None:
        return kwargs
    if "config" in kwargs or "scenario" in kwargs:
        raise ValueError(f"task={task!r} is a configuration: pass no config or scenario with it")
    get_task(task)
    return {**kwargs, "scenario": task}


class _HuntingAEC(parallel_to_aec_wrapper):
    """PettingZoo's parallel-to-AEC conversion, whose ``observe`` hands out arrays the caller
    owns (the conversion's own returns its stored array, which a caller could overwrite)."""

    def observe(self, agent):
        return super().observe(agent).copy()


def env(task: str | None = None, **kwargs: Any):
    """The AEC form, as ``parallel_to_aec`` derives it (with order enforcement); ``task`` as
    in :func:`parallel_env`."""
    return OrderEnforcingWrapper(_HuntingAEC(HuntingParallelEnv(**_with_task(task, kwargs))))


raw_env = env
"""PettingZoo modules export ``raw_env``; here it is the AEC form itself."""


def versioned(version: int):
    """The ``(parallel_env, env)`` constructors of one version: its fields first, the caller's
    keywords over them."""
    fixed = ENV_VERSIONS[version]

    def parallel(task: str | None = None, **kwargs: Any) -> HuntingParallelEnv:
        return parallel_env(task, **{**fixed, **kwargs})

    def aec(task: str | None = None, **kwargs: Any):
        return env(task, **{**fixed, **kwargs})

    parallel.__doc__ = f"The native parallel environment of version {version} ({fixed})."
    aec.__doc__ = f"The AEC form (``parallel_to_aec``) of version {version} ({fixed})."
    return parallel, aec


def pettingzoo_id(version: int) -> str:
    """The id under which ``pettingzoo.make`` finds a version (PettingZoo 1.27 and later)."""
    return f"hunting_env/Hunting-v{version}"


PETTINGZOO_ID = pettingzoo_id(0)
"""The id of version 0."""
PETTINGZOO_ID_V1 = pettingzoo_id(1)
"""The id of version 1 (the observation of ``obs_version=1``)."""
PETTINGZOO_ID_V2 = pettingzoo_id(2)
"""The id of version 2 (and the reward of ``reward_version=2``)."""


def register_pettingzoo() -> bool:
    """Register both forms of every version with PettingZoo's registry when it has one
    (1.27+); on older PettingZoo versions there is nothing to register with and this returns
    ``False``."""
    import pettingzoo

    register = getattr(pettingzoo, "register", None)
    registry = getattr(pettingzoo, "parallel_registry", None)
    if register is None or registry is None:
        return False
    for version in ENV_VERSIONS:
        env_id = pettingzoo_id(version)
        if env_id not in registry:
            module = f"hunting_env.hunting_v{version}"
            register("parallel", id=env_id, entry_point=f"{module}:parallel_env")
            register("aec", id=env_id, entry_point=f"{module}:env")
    return True
