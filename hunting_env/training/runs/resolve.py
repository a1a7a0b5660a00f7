"""Opponents and teammates by name, trained runs included: what the command line and training
pass to the environments, which take policies (``hunting_env.envs``).

A name of a scripted policy is resolved by :mod:`hunting_env.baselines`; a trained run's folder
is loaded here (``policy.load_run``); several, comma-separated, make one
``baselines.registry.Pool`` (self-play's pool of past opponents).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hunting_env.baselines.prey_policies import PreyPolicy, scripted_prey
from hunting_env.baselines.registry import Pool, TeamPolicy, scripted_team
from hunting_env.config import HuntingConfig
from hunting_env.observe.observation import fit_policy, observed_by
from hunting_env.training.runs.policy import LearnedPolicy, load_run


def team_policy(pursuers: str | TeamPolicy, config: HuntingConfig) -> TeamPolicy:
    """The pursuer team named by ``pursuers``: a policy name, a trained run's folder, a batched
    callable itself, or several of these, comma-separated, as a :class:`Pool`."""
    if isinstance(pursuers, str) and "," in pursuers:
        return _pool(pursuers.split(","), config)
    if isinstance(pursuers, str) and Path(pursuers).is_dir():
        team = load_run(pursuers)
        if getattr(team, "side", "pursuers") != "pursuers":
            raise ValueError(
                f"pursuers={pursuers!r} is a run that trained the {team.side}, not a pursuer team"
            )
        return team
    return scripted_team(pursuers, config)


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


def prey_policy(prey: str | PreyPolicy, config: HuntingConfig) -> PreyPolicy:
    """The prey named by ``prey``: a scripted prey's name (``baselines.PREY_POLICIES``), a
    ``train --side prey`` run's folder, a batched callable itself, or several of these,
    comma-separated, as a :class:`Pool`."""
    if isinstance(prey, str) and "," in prey:
        return _prey_pool(prey.split(","), config)
    if isinstance(prey, str) and Path(prey).is_dir():
        learned = LearnedPolicy(prey)
        if learned.side != "prey":
            raise ValueError(f"prey {prey!r} is a run of pursuers, not of a prey")
        return learned
    return scripted_prey(prey, config)


def _prey_pool(specs: list[str], config: HuntingConfig) -> Pool:
    """A :class:`Pool` of the preys ``specs`` on one task: the task observes and acts as the
    pool's learned preys trained to (which must agree, ``prey_settings``), and the scripted
    members are made for that task."""
    if any(not spec.strip() for spec in specs):
        raise ValueError(
            f"prey {','.join(specs)!r} has an empty member; allowed: names or run folders "
            "separated by single commas"
        )
    learned = {spec: prey_policy(spec, config) for spec in specs if Path(spec).is_dir()}
    settings = [run.prey_settings for run in learned.values()]
    if any(s != settings[0] for s in settings):
        raise ValueError(
            f"the pool's learned preys observe or act differently ({settings}); a pool plays "
            "one task, so its runs need one prey_obs_version, prey_obs_nearest and prey_action"
        )
    task = config.replace(**settings[0]) if learned else config
    pool = Pool([learned[spec] if spec in learned else prey_policy(spec, task) for spec in specs])
    pool.prey_settings = settings[0] if learned else None
    return pool


def task_prey(spec: Any, cfg: HuntingConfig):
    """The learned prey that plays a benchmark task's ``prey_0`` (``Task.prey``, a shipped prey
    by name), or ``None`` for the scenario's own prey; ``spec`` is a ``Task`` or a name (a name
    that is no task, a scenario's, has none)."""
    from hunting_env.config.tasks import TASKS

    spec = TASKS.get(spec) if isinstance(spec, str) else spec
    if spec is None or not spec.prey:
        return None
    from hunting_env.training import SHIPPED_DIR

    return prey_policy(str(SHIPPED_DIR / spec.prey), cfg)
