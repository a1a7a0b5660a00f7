"""Module paths of 0.3 that 0.4 moved, kept importable under their old names for one release.

0.4 gave the training layer one folder per concern (docs/architecture.md) and the speed
measurements and the benchmark names that cannot be confused (``hunting_env.speed``,
``hunting_env.benchmark``). Code written against 0.3 keeps working: ``import
hunting_env.training.policy`` and ``python -m hunting_env.training.torchrl_ppo`` reach the module
at its new path (the same module object, not a copy), with a ``DeprecationWarning`` that names
it. ``CHANGELOG.md`` lists every move; the aliases go in 0.5.

:data:`PICKLED` are old paths that the shipped runs' files name (SB3 pickles a recipe's
learning-rate schedule by its class's module), kept without a warning for as long as those runs
ship.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
import warnings

_T = "hunting_env.training"

MOVED: dict[str, str] = {
    # the training layer's rooms (docs/architecture.md)
    f"{_T}.atomic": f"{_T}.runs.atomic",
    f"{_T}.run_record": f"{_T}.runs.record",
    f"{_T}.torch_weights": f"{_T}.runs.weights",
    f"{_T}.recurrent_memory": f"{_T}.runs.episode_memory",
    f"{_T}.policy": f"{_T}.runs.policy",
    f"{_T}.resolve": f"{_T}.runs.resolve",
    f"{_T}.train_args": f"{_T}.recipes.arguments",
    f"{_T}.curriculum": f"{_T}.recipes.curriculum",
    f"{_T}.imitate": f"{_T}.recipes.imitate",
    f"{_T}.starting_points": f"{_T}.recipes.starting_points",
    f"{_T}.side_by_side": f"{_T}.recipes.side_by_side",
    f"{_T}.sb3_train": f"{_T}.backends.sb3.train",
    f"{_T}.sb3_algorithms": f"{_T}.backends.sb3.algorithms",
    f"{_T}.callbacks": f"{_T}.backends.sb3.callbacks",
    f"{_T}.torchrl_ppo": f"{_T}.backends.torchrl.train",
    f"{_T}.torchrl_models": f"{_T}.backends.torchrl.models",
    f"{_T}.torchrl_memory": f"{_T}.backends.torchrl.memory",
    f"{_T}.torchrl_networks": f"{_T}.backends.torchrl.networks",
    f"{_T}.torchrl_settings": f"{_T}.backends.torchrl.settings",
    f"{_T}.torchrl_files": f"{_T}.backends.torchrl.files",
    f"{_T}.rllib_train": f"{_T}.backends.rllib.train",
    f"{_T}.rllib_env": f"{_T}.backends.rllib.env",
    f"{_T}.rllib_actor": f"{_T}.backends.rllib.actor",
    f"{_T}.benchmarl_task": f"{_T}.backends.benchmarl.task",
    f"{_T}.benchmarl_experiment": f"{_T}.backends.benchmarl.experiment",
    f"{_T}.benchmarl_policy": f"{_T}.backends.benchmarl.policy",
    f"{_T}.benchmarl_summary": f"{_T}.evaluation.benchmarl_runs",
    f"{_T}.eval_report": f"{_T}.evaluation.report",
    f"{_T}.scoring": f"{_T}.evaluation.scoring",
    f"{_T}.stats": f"{_T}.evaluation.stats",
    f"{_T}.curves": f"{_T}.evaluation.curves",
    f"{_T}.crossplay": f"{_T}.evaluation.crossplay",
    f"{_T}.best_response": f"{_T}.evaluation.best_response",
    f"{_T}.selfplay": f"{_T}.population.selfplay",
    f"{_T}.ship": f"{_T}.population.ship",
    # one name per meaning: speed measurements and the benchmark (their submodules follow)
    "hunting_env.benchmarks": "hunting_env.speed",
    "hunting_env.leaderboard": "hunting_env.benchmark",
}
"""Old module path -> new one; a package's submodules move with it."""

PICKLED: dict[str, str] = {f"{_T}.hyperparams": f"{_T}.recipes.hyperparams"}
"""Old paths named inside shipped files: kept, silently."""


def _under(name: str, table: dict[str, str]) -> str | None:
    """The key of ``table`` that is ``name`` or a package holding it."""
    return next((old for old in table if name == old or name.startswith(old + ".")), None)


def new_name(old: str) -> str | None:
    """Where the module ``old`` of 0.3 is now, or ``None`` if it did not move."""
    for table in (PICKLED, MOVED):
        before = _under(old, table)
        if before is not None:
            return table[before] + old[len(before) :]
    return None


class _Alias(importlib.abc.Loader):
    """Loads an old path as the module at its new path (one object, two names)."""

    def __init__(self, old: str, new: str) -> None:
        self.old, self.new = old, new

    def create_module(self, spec):
        if not _under(self.old, PICKLED):
            warnings.warn(
                f"{self.old} moved to {self.new} in hunting-env 0.4; the old path goes in 0.5",
                DeprecationWarning,
                stacklevel=2,
            )
        module = importlib.import_module(self.new)
        self.spec = module.__spec__
        return module

    def exec_module(self, module) -> None:
        # the new module is already executed; the import system has just given it the old
        # path's spec, which would make it look like a module of the old name
        module.__spec__ = self.spec

    def get_code(self, fullname: str):  # python -m OLD runs NEW's code as __main__
        spec = importlib.util.find_spec(self.new)
        return spec.loader.get_code(self.new)


class _MovedFinder(importlib.abc.MetaPathFinder):
    """Finds the old paths only; every other import passes by."""

    def find_spec(self, fullname, path=None, target=None):
        if not fullname.startswith("hunting_env."):
            return None
        new = new_name(fullname)
        if new is None:
            return None
        is_package = importlib.util.find_spec(new).submodule_search_locations is not None
        return importlib.machinery.ModuleSpec(
            fullname, _Alias(fullname, new), is_package=is_package
        )


def install() -> None:
    """Put the finder first on ``sys.meta_path`` (once): ``training/hyperparams/`` is a folder
    of YAML files, which the path finder would otherwise take for a namespace package."""
    if not any(isinstance(finder, _MovedFinder) for finder in sys.meta_path):
        sys.meta_path.insert(0, _MovedFinder())
