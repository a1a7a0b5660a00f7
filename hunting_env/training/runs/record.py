"""A training run's record (``run.json``), read and checked in one place for every backend.

A run folder holds its model and ``run.json``: the command's ``args``, the ``config`` it trained
on and, since 0.4, ``observation_fields``, the names of the fields its policy reads, in order.
Records written before that are given the names their ``config`` implies
(``observation.obs_fields``). Anything missing or of the wrong kind is a
:class:`CheckpointError` that names the field, never a ``TypeError`` from deep inside.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

SIDES = ("pursuers", "prey")
"""Who a run trained (``args.side``; self-play writes one run per side)."""

OBSERVATION_SETTINGS = ("obs_version", "obs_last_actions", "obs_history")
"""The ``HuntingConfig`` fields of a run that shape its policy's observation beyond the world's
(which a task has or has not), so that the tasks it plays are built with them."""

EXPORTED_ACTOR_BACKENDS = ("benchmarl", "rllib", "torchrl_tutorial")
"""The backends whose runs write their actor as plain torch weights (``model.pt`` and the record's
``network``; ``runs.weights.actor_mlp``): BenchMARL's, RLlib's and the TorchRL tutorial's
(``examples/torchrl_mappo.py``), all played by ``backends.benchmarl.policy.BenchMARLPolicy``."""


class CheckpointError(ValueError):
    """A run folder or checkpoint is missing, truncated or not a hunting-env run."""


def run_files(run: Path, model: str) -> tuple[Path, Path]:
    """A run folder's ``run.json`` and its ``model`` file; ``CheckpointError`` where either is
    missing."""
    paths = run / "run.json", run / model
    for path in paths:
        if not path.is_file():
            raise CheckpointError(f"{path} does not exist: {run} is not a training run")
    return paths


@dataclass(frozen=True)
class RunRecord:
    """What playing a run needs from its ``run.json``."""

    path: Path
    raw: dict
    algo: str
    scenario: str
    side: str
    backend: str
    observation_settings: dict[str, int]
    observation_fields: tuple[str, ...] | None
    """The fields the run's pursuer policy reads, in order (``None`` for a prey's run)."""
    prey_settings: dict[str, Any] | None = None
    """A prey's run: the ``HuntingConfig`` fields that shaped its observation and action
    (``prey_observation.PREY_SETTINGS``; the defaults where the run predates one)."""

    @property
    def obs_version(self) -> int:
        return self.observation_settings["obs_version"]

    @property
    def args(self) -> dict:
        return self.raw["args"]

    @property
    def seed(self) -> int:
        """The run's training seed (``args.seed``); ``CheckpointError`` where it has none."""
        seed = self.args.get("seed")
        if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
            raise CheckpointError(f"{self.path}: args.seed is {seed!r}; expected an integer >= 0")
        return seed


def read_record(path: Path) -> RunRecord:
    """The checked record at ``path`` (a ``run.json``)."""
    try:
        raw = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise CheckpointError(f"{path} is not a run record ({exc})") from None
    if not isinstance(raw, dict):
        raise CheckpointError(f"{path} is not a run record: expected a JSON object")
    args = _section(raw, "args", path)
    config = _section(raw, "config", path)
    side = args.get("side", "pursuers")
    if side not in SIDES:
        raise CheckpointError(f"{path}: args.side is {side!r}; allowed: {', '.join(SIDES)}")
    settings = observation_settings(config, path)
    fields = raw.get("observation_fields")
    if fields is not None:
        if not isinstance(fields, list) or not all(isinstance(f, str) for f in fields):
            raise CheckpointError(f"{path}: 'observation_fields' must be a list of field names")
        fields = tuple(fields)
    elif side == "pursuers":
        fields = implied_fields(config, settings)
    return RunRecord(
        path=path,
        raw=raw,
        algo=_text(args, "algo", path),
        scenario=_text(args, "scenario", path),
        side=side,
        backend=_text(args, "backend", path, default="sb3"),
        observation_settings=settings,
        observation_fields=fields,
        prey_settings=prey_settings(config) if side == "prey" else None,
    )


def observation_settings(config: Any, path: Path | str = "run.json") -> dict[str, int]:
    """The :data:`OBSERVATION_SETTINGS` of a run's ``config`` (0 where the run predates one);
    ``CheckpointError`` naming the field for a value that is not a non-negative integer."""
    config = config if isinstance(config, dict) else {}
    settings = {}
    for name in OBSERVATION_SETTINGS:
        value = config.get(name, 0)
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise CheckpointError(
                f"{path}: config.{name} is {value!r}; expected a non-negative integer"
            )
        settings[name] = value
    if settings["obs_version"] not in (0, 1):
        raise CheckpointError(
            f"{path}: config.obs_version is {settings['obs_version']}; allowed: 0, 1"
        )
    return settings


def prey_settings(config: dict) -> dict[str, Any]:
    """The prey observation and action settings of a prey run's ``config``, each field's
    default where the run predates it."""
    from hunting_env.config import HuntingConfig
    from hunting_env.observe.prey_observation import PREY_SETTINGS

    defaults = HuntingConfig()
    return {name: config.get(name, getattr(defaults, name)) for name in PREY_SETTINGS}


def implied_fields(config: dict, settings: dict[str, int]) -> tuple[str, ...]:
    """The observation fields of a record written before records named them: those of its
    configuration (with the world's, if it had any), else of its observation settings alone."""
    from hunting_env.config import HuntingConfig, field_names
    from hunting_env.observe.observation import obs_fields

    known = {k: v for k, v in config.items() if k in field_names()}
    try:
        cfg = HuntingConfig(**known)
    except (TypeError, ValueError):  # a record of another version: its settings still hold
        cfg = HuntingConfig(**settings)
    return obs_fields(cfg.replace(**settings))


def _section(raw: dict, name: str, path: Path) -> dict:
    value = raw.get(name)
    if not isinstance(value, dict):
        raise CheckpointError(f"{path}: {name!r} is {value!r}; expected an object")
    return value


def _text(args: dict, name: str, path: Path, default: str | None = None) -> str:
    value = args.get(name, default)
    if not isinstance(value, str) or not value:
        raise CheckpointError(f"{path}: args.{name} is {value!r}; expected a name")
    return value


def playable_record(cfg, algo: str, seed: int, scenario: str, backend: str) -> dict[str, Any]:
    """What :func:`read_record` needs to play a pursuers' run trained on ``cfg`` (a
    ``HuntingConfig``): its ``args``, its ``config``, the ``observation_fields`` its policy reads
    and their ``obs_size``; a run's writer adds what else it records."""
    from hunting_env.observe.observation import obs_dim, obs_fields

    return {
        "args": {"algo": algo, "seed": seed, "scenario": scenario, "backend": backend},
        "config": dataclasses.asdict(cfg),
        "observation_fields": list(obs_fields(cfg)),
        "obs_size": obs_dim(cfg),
    }


__all__ = [
    "EXPORTED_ACTOR_BACKENDS",
    "OBSERVATION_SETTINGS",
    "SIDES",
    "CheckpointError",
    "RunRecord",
    "observation_settings",
    "playable_record",
    "read_record",
    "run_files",
]


def check_model_inputs(record, inputs: int) -> None:
    """``CheckpointError`` where a model takes another number of inputs than its record's
    observation has fields (a pursuers' run) or than its prey observation settings give (a
    prey's run): the record and the model are not of one run."""
    if record.side == "prey":
        _check_prey_inputs(record, inputs)
        return
    fields = record.observation_fields
    if fields is not None and len(fields) != inputs:
        raise CheckpointError(
            f"{record.path} describes an observation of {len(fields)} fields "
            f"({record.observation_settings}), but the run's model takes {inputs} inputs: "
            "the record and the model are not of one run"
        )


def _check_prey_inputs(record, inputs: int) -> None:
    from hunting_env.observe.prey_observation import prey_obs_dim

    settings, config = record.prey_settings, record.raw.get("config") or {}
    n = config.get("n_pursuers", 3)
    version, nearest = settings["prey_obs_version"], settings["prey_obs_nearest"]
    speed = settings["prey_action"] == "turn_and_speed"
    sizes = {prey_obs_dim(n, world, speed, version, nearest) for world in (False, True)}
    if inputs not in sizes:
        raise CheckpointError(
            f"{record.path} says prey_obs_version={version} (prey_obs_nearest={nearest}, "
            f"prey_action={settings['prey_action']!r}, {n} pursuers): an observation of "
            f"{' or '.join(map(str, sorted(sizes)))} values, but the run's model takes {inputs} "
            "inputs: the record and the model are not of one run"
        )
