"""Reading the versioned hyperparameter files of ``hunting_env/training/recipes/hyperparams/`` (RL
Zoo's layout)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

HYPERPARAMS_DIR = Path(__file__).parent / "hyperparams"
ALGOS = ("ppo", "sac", "recurrent_ppo", "mappo", "ippo")
"""SB3's PPO and SAC and sb3-contrib's RecurrentPPO (``backends/sb3/train.py``); TorchRL's MAPPO and
IPPO (``backends/torchrl/train.py``)."""
ACTIVATIONS = ("tanh", "relu", "elu", "leaky_relu")
RUN_KEYS = {
    "n_timesteps",
    "policy",
    "n_envs",
    "normalize",
    "policy_kwargs",
    "env_kwargs",
    "mixture",
    "validation",
    "stages",
    "tolerance_curriculum",
    "clone",
}
SCHEDULES = ("linear",)
TRAINING_DISTRIBUTION = ("sensing_delay_max", "sensing_dropout_max")
"""``env_kwargs`` fields that draw each training episode's sensing from a range; validation
plays the named scenarios without them (``validation_configs``)."""


class HyperparamError(ValueError):
    """A hyperparameter file is missing, malformed or names something unknown."""


def load_hyperparams(algo: str, scenario: str, path: str | Path | None = None) -> dict[str, Any]:
    """The section ``scenario`` (or ``default``) of ``path`` (``hyperparams/<algo>.yml``)."""
    import yaml

    if algo not in ALGOS:
        raise HyperparamError(f"unknown algorithm {algo!r}; allowed: {list(ALGOS)}")
    path = recipe_path(algo, path)
    if not path.is_file():
        shipped = sorted(p.stem for p in HYPERPARAMS_DIR.glob("*.yml"))
        raise HyperparamError(
            f"hyperparameter file {path} does not exist; the shipped recipes, by name: {shipped}"
        )
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise HyperparamError(f"hyperparameter file {path} is not valid YAML: {exc}") from None
    if not isinstance(data, dict):
        raise HyperparamError(f"hyperparameter file {path} must map scenario names to settings")
    section = data.get(scenario, data.get("default"))
    if not isinstance(section, dict):
        raise HyperparamError(f"{path} has no section {scenario!r} and no 'default' section")
    params = dict(section)
    for key in ("n_timesteps", "n_envs"):
        value = params.get(key)
        if not isinstance(value, int) or isinstance(value, bool) or value < 1:
            raise HyperparamError(f"{path} [{scenario}] {key}={value!r}; allowed: an integer >= 1")
    for key in ("normalize", "policy_kwargs", "env_kwargs", "mixture"):
        value = params.setdefault(key, {})
        if key == "normalize" and isinstance(value, bool):
            params[key] = {"norm_obs": value, "norm_reward": value}
        elif not isinstance(value, dict):
            raise HyperparamError(f"{path} [{scenario}] {key} must be a mapping, got {value!r}")
    for field, values in params["mixture"].items():
        if not isinstance(values, list) or not values:
            raise HyperparamError(
                f"{path} [{scenario}] mixture.{field}={values!r}; allowed: a non-empty list"
            )
    validation = params.setdefault("validation", [])
    if not isinstance(validation, list) or not all(isinstance(v, str) for v in validation):
        raise HyperparamError(
            f"{path} [{scenario}] validation={validation!r}; allowed: a list of scenario names"
        )
    stages = params.setdefault("stages", [])
    if not isinstance(stages, list) or not all(
        isinstance(end, int) and not isinstance(end, bool) and end >= 1 for end in stages
    ):
        raise HyperparamError(
            f"{path} [{scenario}] stages={stages!r}; allowed: a list of agent-step counts >= 1"
        )
    from hunting_env.training.recipes.curriculum import ToleranceCurriculum

    try:
        ToleranceCurriculum.from_hyperparams(
            params.get("tolerance_curriculum"), f"{path} [{scenario}]"
        )
    except ValueError as exc:
        raise HyperparamError(str(exc)) from None
    from hunting_env.training.recipes.imitate import CloneSettings

    try:
        CloneSettings.from_hyperparams(params.get("clone"), f"{path} [{scenario}]")
    except ValueError as exc:
        raise HyperparamError(str(exc)) from None
    rate = params.get("learning_rate")
    if isinstance(rate, dict):
        if rate.get("schedule") not in SCHEDULES or set(rate) != {"schedule", "initial", "final"}:
            raise HyperparamError(
                f"{path} [{scenario}] learning_rate={rate!r}; allowed: a number or "
                "{schedule: linear, initial: <number>, final: <number>}"
            )
    activation = params["policy_kwargs"].get("activation_fn")
    if activation is not None and activation not in ACTIVATIONS:
        raise HyperparamError(
            f"{path} [{scenario}] activation_fn={activation!r}; allowed: {list(ACTIVATIONS)}"
        )
    return params


def recipe_path(algo: str, path: str | Path | None) -> Path:
    """The file of a recipe: ``hyperparams/<algo>.yml`` for none, ``hyperparams/<name>.yml``
    for a bare name (``ippo_gru``), else the path as given."""
    if path is None or str(path) == "":
        return HYPERPARAMS_DIR / f"{algo}.yml"
    path = Path(path)
    if len(path.parts) == 1 and not path.suffix:
        return HYPERPARAMS_DIR / f"{path}.yml"
    return path


def validation_configs(names: list[str], env_kwargs: dict[str, Any]) -> list[Any]:
    """The validation scenarios as the test suite plays them: with the run's ``env_kwargs``
    but those of :data:`TRAINING_DISTRIBUTION`, which widen what is trained on."""
    from hunting_env.config.hunting_config import HuntingConfig

    task = {k: v for k, v in env_kwargs.items() if k not in TRAINING_DISTRIBUTION}
    return [HuntingConfig.from_scenario(name, **task) for name in names]


def with_changes(params: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """The recipe ``params`` with the config ``changes`` (``--set FIELD=VALUE``) in its
    ``env_kwargs``, and the fields they set taken out of its ``mixture``: a change holds for
    every training and validation configuration."""
    if not changes:
        return params
    mixture = {k: v for k, v in params["mixture"].items() if k not in changes}
    return {**params, "env_kwargs": {**params["env_kwargs"], **changes}, "mixture": mixture}


def split(params: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """Run settings (RUN_KEYS) and the algorithm's own keyword arguments."""
    run = {k: v for k, v in params.items() if k in RUN_KEYS}
    algo_kwargs = {k: v for k, v in params.items() if k not in RUN_KEYS}
    return run, algo_kwargs


def mixture_configs(base: Any, mixture: dict[str, list]) -> list[Any]:
    """Every combination of the ``mixture`` values applied to the config ``base``, in the
    order of the lists (the last field varies fastest); ``[base]`` for an empty mixture."""
    import itertools

    fields = list(mixture)
    combos = itertools.product(*(mixture[f] for f in fields))
    return [base.replace(**dict(zip(fields, values))) for values in combos] or [base]


class LinearSchedule:
    """A learning rate going linearly from ``initial`` to ``final`` over the run (SB3 calls it
    with the fraction of the run that remains, 1 at the start and 0 at the end)."""

    def __init__(self, initial: float, final: float) -> None:
        self.initial, self.final = float(initial), float(final)

    def __call__(self, progress_remaining: float) -> float:
        # SB3 counts whole rollouts, so a run shorter than one rollout overshoots: clamp, or the
        # rate would turn negative.
        remaining = min(max(progress_remaining, 0.0), 1.0)
        return self.final + (self.initial - self.final) * remaining


def algo_kwargs_for_sb3(algo_kwargs: dict[str, Any]) -> dict[str, Any]:
    """The algorithm's keyword arguments with a scheduled learning rate made a callable."""
    out = dict(algo_kwargs)
    rate = out.get("learning_rate")
    if isinstance(rate, dict):
        out["learning_rate"] = LinearSchedule(rate["initial"], rate["final"])
    return out


def policy_kwargs(raw: dict[str, Any]) -> dict[str, Any]:
    """``policy_kwargs`` with the activation's name turned into the torch class."""
    import torch.nn as nn

    classes = {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU}
    out = dict(raw)
    if "activation_fn" in out:
        out["activation_fn"] = classes[out["activation_fn"]]
    return out


def whole_rollouts(steps: int, rollout: int, done: int = 0) -> int:
    """The agent-step count a run that has trained ``done`` stops at when asked for ``steps``:
    what remains, rounded down to whole rollouts of ``rollout`` agent-steps (one at least), so
    that the run stops exactly there rather than past ``steps``; ``done`` if nothing remains."""
    if steps <= done:
        return done
    return done + max(rollout, (steps - done) // rollout * rollout)
