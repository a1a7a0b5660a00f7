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

    if algo not in ALGOS:
        raise HyperparamError(f"unknown algorithm {algo!r}; allowed: {list(ALGOS)}")
    path = recipe_path(algo, path)
    if not path.is_file():
        shipped = sorted(p.stem for p in HYPERPARAMS_DIR.glob("*.yml"))
        raise HyperparamError(
            f"hyperparameter file {path} does not exist; the shipped recipes, by name: {shipped}"
        )
    data = _read_yaml(path)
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
    check_algorithm_settings(params, f"{path} [{scenario}]")
    return params


def _integer(low: int):
    def ok(value: Any) -> bool:
        return isinstance(value, int) and not isinstance(value, bool) and value >= low

    return ok, f"an integer >= {low}"


def _number(low: float, high: float = float("inf"), open_low: bool = False):
    def ok(value: Any) -> bool:
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            return False
        return (low < value if open_low else low <= value) and value <= high

    bound = f"> {low}" if open_low else f">= {low}"
    return ok, f"a number {bound}" + ("" if high == float("inf") else f" and <= {high}")


ALGORITHM_SETTINGS = {
    "n_steps": _integer(1),
    "batch_size": _integer(1),
    "n_epochs": _integer(1),
    "buffer_size": _integer(1),
    "learning_starts": _integer(0),
    "train_freq": _integer(1),
    "gradient_steps": _integer(1),
    "gamma": _number(0.0, 1.0, open_low=True),
    "gae_lambda": _number(0.0, 1.0),
    "clip_range": _number(0.0, open_low=True),
    "ent_coef": (
        lambda v: _number(0.0)[0](v) or (isinstance(v, str) and v.startswith("auto")),
        "a number >= 0 (or SAC's 'auto', 'auto_<initial>')",
    ),
    "vf_coef": _number(0.0),
    "max_grad_norm": _number(0.0, open_low=True),
    "tau": _number(0.0, 1.0, open_low=True),
}
"""The algorithm's settings a recipe may give, each with what it allows: checked before any
work, since SB3 takes most of them unchecked (``n_epochs: -1`` trains nothing and then fails)."""
NORMALIZE_KEYS = ("norm_obs", "norm_reward", "clip_obs", "clip_reward", "gamma", "epsilon")
"""``VecNormalize``'s settings, which ``normalize`` may set."""
POLICIES = ("MlpPolicy", "MlpLstmPolicy")
"""The policy classes a recipe may name: the observations are vectors (no images)."""


def check_algorithm_settings(params: dict[str, Any], where: str) -> None:
    """Refuse, in one line naming the key, an algorithm setting of the wrong type or range,
    a learning rate that is not a positive number or schedule, an unknown ``normalize`` key or
    a policy class that cannot read this environment's observations."""
    for key, (ok, allowed) in ALGORITHM_SETTINGS.items():
        if key in params and not ok(params[key]):
            raise HyperparamError(f"{where} {key}={params[key]!r}; allowed: {allowed}")
    rate = params.get("learning_rate")
    positive, _ = _number(0.0, open_low=True)
    rates = [rate["initial"], rate["final"]] if isinstance(rate, dict) else [rate]
    if rate is not None and not all(map(positive, rates)):
        raise HyperparamError(
            f"{where} learning_rate={rate!r}; allowed: a number > 0 or "
            "{schedule: linear, initial: <number > 0>, final: <number > 0>}"
        )
    unknown = sorted(set(params["normalize"]) - set(NORMALIZE_KEYS))
    if unknown:
        raise HyperparamError(
            f"{where} normalize has unknown key(s) {unknown}; allowed: {list(NORMALIZE_KEYS)}"
        )
    policy = params.get("policy", "MlpPolicy")
    if policy not in POLICIES:
        raise HyperparamError(f"{where} policy={policy!r}; allowed: {list(POLICIES)}")


def _read_yaml(path: Path) -> Any:
    """The file's YAML; a syntax error is one line with its place, not YAML's four."""
    import yaml

    try:
        return yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise HyperparamError(
            f"hyperparameter file {path} is not valid YAML{where}: {problem}"
        ) from None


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


def announce_rounding(requested: int, total: int, rollout: int) -> None:
    """Say so where :func:`whole_rollouts` changed the budget: below one rollout the run
    trains one (up), else it stops at the last whole rollout (down). Every backend says it
    alike."""
    if total != requested:
        direction = "up to one rollout" if total > requested else "down to whole rollouts"
        print(f"training {total} agent-steps: {requested} rounded {direction} of {rollout}")
