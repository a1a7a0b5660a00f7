"""A curriculum on the capture tolerances: capture is easy at first and tightens to the task's.

Capture, and with it the bonus that ends the episode, needs every pursuer within ``capture_tol_r``
of the circle and ``capture_tol_beta`` of its slot at once. Early in training, while the policy
still explores widely, that conjunction is rare, and a run that finds it late, with its action
noise and learning rate already small, can stay in a local optimum. The curriculum starts the
tolerances at ``start_factor`` times the task's and shrinks them linearly to the task's own by
agent-step ``until``; from then on the training task is the evaluated one. The periodic
validation always uses the task's tolerances.

In the hyperparameter file::

    tolerance_curriculum: {start_factor: 3.0, until: 10000000}
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

TOLERANCES = ("capture_tol_r", "capture_tol_beta")
"""The config fields the curriculum scales."""


def tolerances_of(config: Any) -> dict[str, float]:
    """A config's own capture tolerances, by :data:`TOLERANCES` name."""
    return {name: getattr(config, name) for name in TOLERANCES}


@dataclass(frozen=True)
class ToleranceCurriculum:
    """Capture tolerances ``start_factor`` times the task's at agent-step 0, the task's at
    ``until`` and after, linear in between."""

    start_factor: float
    until: int

    @classmethod
    def from_hyperparams(cls, value: Any, where: str) -> ToleranceCurriculum | None:
        """The curriculum of a hyperparameter section's ``tolerance_curriculum`` (``None``
        when absent); ``ValueError`` naming ``where`` for anything else."""
        if value is None:
            return None
        if (
            not isinstance(value, dict)
            or set(value) != {"start_factor", "until"}
            or isinstance(value["until"], bool)
            or not isinstance(value["until"], int)
            or value["until"] < 1
            or not isinstance(value["start_factor"], (int, float))
            or not 1.0 <= value["start_factor"] <= 10.0
        ):
            raise ValueError(
                f"{where} tolerance_curriculum={value!r}; allowed: "
                "{start_factor: <number in [1, 10]>, until: <agent-steps >= 1>}"
            )
        return cls(float(value["start_factor"]), value["until"])

    @classmethod
    def from_option(cls, pair: Any, flag: str) -> ToleranceCurriculum | None:
        """The curriculum of a command line's ``FLAG FACTOR UNTIL`` (``None`` when not
        given), checked as :meth:`from_hyperparams` checks a recipe's."""
        if pair is None:
            return None
        factor, until = pair
        value = {"start_factor": float(factor), "until": int(float(until))}
        return cls.from_hyperparams(value, flag)

    def factor(self, agent_steps: int) -> float:
        """The tolerance multiplier at ``agent_steps``."""
        remaining = max(0.0, 1.0 - agent_steps / self.until)
        return 1.0 + (self.start_factor - 1.0) * remaining

    def tolerances(self, base: dict[str, float], agent_steps: int) -> dict[str, float]:
        """The capture tolerances at ``agent_steps``, from the task's own ``base`` (by
        :data:`TOLERANCES` name); a bearing tolerance stops at pi, beyond which it means
        nothing."""
        factor = self.factor(agent_steps)
        scaled = {name: base[name] * factor for name in TOLERANCES}
        scaled["capture_tol_beta"] = min(scaled["capture_tol_beta"], math.pi)
        return scaled

    def configs_at(self, configs: list, agent_steps: int) -> list:
        """Each of the task's own ``configs`` with its tolerances scaled for ``agent_steps``."""
        return [cfg.replace(**self.tolerances(tolerances_of(cfg), agent_steps)) for cfg in configs]
