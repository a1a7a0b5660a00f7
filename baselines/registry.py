"""Policies by name: the scripted ones, and any factory of the user's as ``module:callable``.

A policy is a batched callable ``obs (..., d) -> actions (..., 2)`` of normalised actions; a
factory takes the task's ``HuntingConfig`` and returns one. The evaluation and the renderer
accept any of these names (``--policy cooperative``, ``--policy my_package.pursuers:make``).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from hunting_env.baselines.lyapunov import CooperativeLyapunovPolicy, IndividualLyapunovPolicy
from hunting_env.baselines.policies import PurePursuitPolicy, RandomPolicy
from hunting_env.baselines.safe import SafeCooperativePolicy
from hunting_env.config import HuntingConfig
from hunting_env.observation import fit_policy, observed_by

POLICIES: dict[str, Callable[..., Any]] = {
    "cooperative": CooperativeLyapunovPolicy,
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
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise ValueError(f"policy {spec!r}: cannot import {module_name!r} ({exc})") from None
    factory = getattr(module, attribute, None)
    if not callable(factory):
        raise ValueError(f"policy {spec!r}: {module_name} has no callable {attribute!r}")
    return factory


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


def team_policy(pursuers: str | TeamPolicy, config: HuntingConfig) -> TeamPolicy:
    """The pursuer team named by ``pursuers``, for those who train or test a prey against
    it: a policy name as :func:`make_policy` takes, a trained run's folder (the ``train``
    extra), or a batched callable itself; several, comma-separated, make a :class:`Pool`."""
    if callable(pursuers):
        return pursuers
    if isinstance(pursuers, str) and "," in pursuers:
        return _pool(pursuers.split(","), config)
    if not isinstance(pursuers, str):
        raise ValueError(
            f"pursuers={pursuers!r} is invalid; allowed: a policy name {sorted(POLICIES)}, "
            "MODULE:CALLABLE, a run folder or a callable obs (B, n, d) -> actions (B, n, 2)"
        )
    if Path(pursuers).is_dir():
        from hunting_env.training.policy import load_run

        team = load_run(pursuers)
        if getattr(team, "side", "pursuers") != "pursuers":
            raise ValueError(
                f"pursuers={pursuers!r} is a run that trained the {team.side}, not a pursuer team"
            )
        return team
    return make_policy(pursuers, config)


def _pool(specs: list[str], config: HuntingConfig) -> Pool:
    """A :class:`Pool` of the teams ``specs``, each fed the fields it reads of one task: the
    task observes as the pool's trained runs do (which must agree), and the scripted members
    are made for that task."""
    runs = {spec: team_policy(spec, config) for spec in specs if Path(spec).is_dir()}
    settings = [getattr(run, "observation_settings", None) for run in runs.values()]
    if any(s != settings[0] for s in settings):
        raise ValueError(
            f"the pool's runs observe differently ({settings}); a pool plays one task, so its "
            "runs need one observation version and one number of remembered actions"
        )
    task = observed_by(next(iter(runs.values())), config) if runs else config
    members = [runs[spec] if spec in runs else team_policy(spec, task) for spec in specs]
    pool = Pool([fit_policy(member, task)[1] for member in members])
    pool.observation_settings = settings[0] if runs else None
    return pool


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
