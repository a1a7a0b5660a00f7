"""Constructors in PettingZoo's conventions: ``parallel_env`` (native) and ``env`` (AEC)."""

from __future__ import annotations

from typing import Any

from pettingzoo.utils.conversions import parallel_to_aec_wrapper
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

from hunting_env.config.suites import get_task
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


PETTINGZOO_ID = "hunting_env/Hunting-v0"
"""The id under which ``pettingzoo.make`` finds the environment (PettingZoo 1.27 and later)."""
PETTINGZOO_ID_V1 = "hunting_env/Hunting-v1"
"""The id of version 1 (the observation of ``obs_version=1``)."""


def register_pettingzoo() -> bool:
    """Register both forms with PettingZoo's registry when it has one (1.27+); on older
    PettingZoo versions there is nothing to register with and this returns ``False``."""
    import pettingzoo

    register = getattr(pettingzoo, "register", None)
    registry = getattr(pettingzoo, "parallel_registry", None)
    if register is None or registry is None:
        return False
    for env_id, module in ((PETTINGZOO_ID, "envs.constructors"), (PETTINGZOO_ID_V1, "hunting_v1")):
        if env_id not in registry:
            register("parallel", id=env_id, entry_point=f"hunting_env.{module}:parallel_env")
            register("aec", id=env_id, entry_point=f"hunting_env.{module}:env")
    return True
