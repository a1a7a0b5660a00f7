"""The ``VecEnv`` methods that address slots alike in every vector env of the package."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnvIndices


class SlotMethods:
    """The ``VecEnv`` methods that address slots alike in every vector env of the package:
    ``env_method`` calls the env's own method once, no slot is wrapped, and indices are
    checked against ``num_envs``."""

    num_envs: int

    def env_method(
        self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs
    ) -> list[Any]:
        """Call a method of this env once, e.g. ``env_method("seed", 3)``; the result is
        returned for every slot asked for."""
        method = getattr(self, method_name, None)
        if method_name.startswith("_") or not callable(method):
            raise AttributeError(f"{type(self).__name__} has no public method {method_name!r}")
        result = method(*method_args, **method_kwargs)
        return [result for _ in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        """No slot is wrapped in a Gymnasium wrapper."""
        return [False for _ in self._indices(indices)]

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, (int, np.integer)):
            chosen = [int(indices)]
        else:
            chosen = [int(k) for k in (indices if isinstance(indices, Iterable) else [indices])]
        bad = [k for k in chosen if not 0 <= k < self.num_envs]
        if bad:
            raise IndexError(
                f"slot indices {bad} are out of range; allowed: 0..{self.num_envs - 1}"
            )
        return chosen


def final_slot_infos(out, ended: np.ndarray, n: int, prey_learns: bool) -> list[dict[str, Any]]:
    """The slots' infos of one group's step (``n`` pursuers, one slot each, or one slot
    per episode where the prey learns): empty but where an episode ended."""
    final = out.final_infos
    if prey_learns:
        infos: list[dict[str, Any]] = [{} for _ in range(len(ended))]
        for b in np.flatnonzero(ended):
            infos[b] = {
                "terminal_observation": out.final_prey_obs[b],
                "TimeLimit.truncated": bool(out.truncated[b]),
                "is_success": not bool(final["is_success"][b]),
                "captured": bool(final["is_success"][b]),
                "time": float(final["time"][b]),
            }
        return infos
    infos = [{} for _ in range(len(ended) * n)]
    for b in np.flatnonzero(ended):
        for i in range(n):
            infos[b * n + i] = {
                "terminal_observation": out.final_obs[b, i],
                "TimeLimit.truncated": bool(out.truncated[b]),
                "is_success": bool(final["is_success"][b]),
                "distance_error": float(final["distance_error"][b, i]),
                "bearing_error": float(final["bearing_error"][b, i]),
                "formation_error": float(final["formation_error"][b]),
                "time": float(final["time"][b]),
                "collisions": int(final["collisions"][b, i]),
            }
    return infos
