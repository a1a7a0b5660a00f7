"""Policies by name: the scripted ones, and any factory of the user's as ``module:callable``.

A policy is a batched callable ``obs (..., d) -> actions (..., 2)`` of normalised actions; a
factory takes the task's ``HuntingConfig`` and returns one. The evaluation and the renderer
accept any of these names (``--policy cooperative``, ``--policy my_package.pursuers:make``).
"""

from __future__ import annotations

import importlib
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from hunting_env.baselines.lyapunov import (
    CooperativeLyapunovPolicy,
    FeedforwardLyapunovPolicy,
    IndividualLyapunovPolicy,
)
from hunting_env.baselines.memory import has_memory, start_episodes
from hunting_env.baselines.policies import PurePursuitPolicy, RandomPolicy
from hunting_env.baselines.safe import SafeCooperativePolicy
from hunting_env.config import HuntingConfig

POLICIES: dict[str, Callable[..., Any]] = {
    "cooperative": CooperativeLyapunovPolicy,
    "cooperative_feedforward": FeedforwardLyapunovPolicy,
    "individual": IndividualLyapunovPolicy,
    "pure_pursuit": PurePursuitPolicy,
    "safe_cooperative": SafeCooperativePolicy,
    "random": lambda config, seed=0: RandomPolicy(seed=seed, config=config),
}
"""Scripted policies by name: each takes the task's ``HuntingConfig``. ``random`` is seeded
(seed 0 unless given), so that two evaluations agree."""


def policy_factory(spec: str) -> Callable[[HuntingConfig], Any]:
    """The factory named by ``spec``: a key of :data:`POLICIES`, or ``module:callable``
    (imported from the current environment; the callable takes a ``HuntingConfig``)."""
    if spec in POLICIES:
        return POLICIES[spec]
    module_name, sep, attribute = spec.partition(":")
    if not sep or not module_name or not attribute:
        raise ValueError(
            f"unknown policy {spec!r}; allowed: {sorted(POLICIES)} or MODULE:CALLABLE "
            "(a function of a HuntingConfig that returns a batched policy)"
        )
    try:
        module = _import_from_here(module_name)
    except ImportError as exc:
        raise ValueError(f"policy {spec!r}: cannot import {module_name!r} ({exc})") from None
    factory = getattr(module, attribute, None)
    if not callable(factory):
        raise ValueError(f"policy {spec!r}: {module_name} has no callable {attribute!r}")
    return factory


def _import_from_here(module_name: str):
    """Import ``module_name`` with the current folder on the path, as ``python -m`` and the
    interpreter have it (a console script's path starts at its own folder instead)."""
    here = os.getcwd()
    if here not in sys.path and "" not in sys.path:
        sys.path.append(here)  # after the installed packages: a local file shadows none of them
    return importlib.import_module(module_name)


def policy_name(spec: str) -> str:
    """The name a policy is reported under: ``NAME`` of ``NAME=MODULE:CALLABLE``, else the
    spec itself with ``:`` as ``.`` (``mypackage.policies.make_policy``), so that a results
    file can carry it."""
    name, sep, _ = spec.partition("=")
    return name if sep else spec.replace(":", ".")


def policy_target(spec: str) -> str:
    """What a policy spec plays: ``MODULE:CALLABLE`` of ``NAME=MODULE:CALLABLE``, else the
    spec itself (a policy's name or ``MODULE:CALLABLE``)."""
    name, sep, target = spec.partition("=")
    return target if sep else spec


def make_policy(spec: str, config: HuntingConfig) -> Callable[[Any], Any]:
    """The policy named by ``spec`` for the task ``config``; ``ValueError`` if the factory
    does not return a callable."""
    policy = policy_factory(spec)(config)
    if not callable(policy):
        raise ValueError(
            f"policy {spec!r} returned {type(policy).__name__}, not a callable "
            "obs (..., d) -> actions (..., 2)"
        )
    return policy


TeamPolicy = Callable[[np.ndarray], np.ndarray]
"""A pursuer team: observations ``(B, n, d)`` to normalised actions ``(B, n, 2)``."""


def scripted_team(pursuers: str | TeamPolicy, config: HuntingConfig) -> TeamPolicy:
    """The pursuer team ``pursuers`` for the task ``config``: a batched callable itself, a
    policy name as :func:`make_policy` takes, or several names, comma-separated, as a
    :class:`Pool`. A trained run's folder is loaded above the environments
    (``hunting_env.training.runs.resolve.team_policy``), and refused here with a pointer to it."""
    if callable(pursuers):
        return pursuers
    if not isinstance(pursuers, str):
        raise ValueError(
            f"pursuers={pursuers!r} is invalid; allowed: a policy name {sorted(POLICIES)}, "
            "MODULE:CALLABLE, or a callable obs (B, n, d) -> actions (B, n, 2)"
        )
    if "," in pursuers:
        return Pool([scripted_team(spec, config) for spec in pursuers.split(",")])
    refuse_run_folder(pursuers, "pursuers", "team_policy")
    return make_policy(pursuers, config)


def per_config(spec, configs: list[HuntingConfig], resolve: Callable) -> list:
    """One policy per configuration, as the vector environments take them: ``spec`` itself
    when it is a list or tuple of one policy per configuration, else ``resolve(spec, c)`` for
    each configuration ``c``."""
    if isinstance(spec, (list, tuple)):
        if len(spec) != len(configs) or not all(callable(s) for s in spec):
            raise ValueError(
                f"a sequence of {len(spec)} policies for {len(configs)} configurations; allowed: "
                "one batched callable per configuration, or one name or callable for all"
            )
        return list(spec)
    policies = [resolve(spec, c) for c in configs]
    if len(configs) > 1 and has_memory(policies[0]) and policies[0] is policies[1]:
        # its memory holds one batch of episodes: every configuration's would overwrite it
        raise ValueError(
            "a policy with memory (episodes_started) plays one batch of episodes; for "
            f"{len(configs)} configurations give a list of one such policy per configuration"
        )
    return policies


def refuse_run_folder(spec: str, who: str, resolver: str) -> None:
    """A ``ValueError`` if ``spec`` is a folder: the environments take policies, and a
    trained run's folder becomes one in the training layer (``resolver``)."""
    if Path(spec).is_dir():
        raise ValueError(
            f"{who}={spec!r} is a folder; load a trained run first, "
            f"{who}=hunting_env.training.runs.resolve.{resolver}({spec!r}, config) "
            "(the train extra), "
            "or pass a scripted policy's name or a batched callable"
        )


def refuse_unplayed_members(policies: list, num_episodes: int) -> None:
    """A ``ValueError`` if a pool (:class:`Pool`) has more members than a
    configuration has episodes: it gives episode ``b`` to member ``b % len(members)``, so the
    members past the ``num_episodes``-th would never play."""
    for policy in policies:
        members = getattr(policy, "members", None)
        if members is not None and len(members) > num_episodes:
            raise ValueError(
                f"a pool of {len(members)} opponents over {num_episodes} episodes per "
                f"configuration: members {num_episodes + 1}-{len(members)} would never play; "
                f"allowed: at most {num_episodes} members, or at least {len(members)} episodes "
                "per configuration (a recipe's n_envs)"
            )


class Pool:
    """Several batched policies as one: row ``b`` of a batch is played by member
    ``b % len(members)``, so that each episode of a vector env meets one member for good
    (self-play's pool of past opponents)."""

    def __init__(self, members: list[Callable[[np.ndarray], np.ndarray]]) -> None:
        if not members:
            raise ValueError("a pool needs at least one policy")
        self.members = list(members)
        self.observation_settings: dict | None = None
        """The observation the members were fitted to (``observation.fit_policy``)."""
        if any(has_memory(member) for member in self.members):  # then the pool remembers
            self.episodes_started = self._members_started

    def _members_started(self, starts: np.ndarray) -> None:
        """Tell each member with memory which of its own rows start anew."""
        for k, member in enumerate(self.members):
            start_episodes(member, np.asarray(starts)[k :: len(self.members)])

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = np.asarray(obs)
        parts = [
            (rows, np.asarray(member(obs[rows])))
            for k, member in enumerate(self.members)
            if (rows := np.arange(k, len(obs), len(self.members))).size
        ]
        out = np.empty((len(obs), *parts[0][1].shape[1:]), dtype=parts[0][1].dtype)
        for rows, actions in parts:
            out[rows] = actions
        return out
