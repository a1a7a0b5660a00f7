"""Every reference the project ships, as the benchmark plays them: the scripted laws by name and
the shipped teams by run folder. The tiers are calibrated against all of them
(docs/benchmark/README.md, "Calibration"), and ``hunting-env benchmark --references`` plays them."""

from __future__ import annotations

from hunting_env.baselines import POLICIES
from hunting_env.training import (
    SHIPPED_MEMORY_TEAM,
    SHIPPED_POLICY,
    SHIPPED_POLICY_V0,
    SHIPPED_POLICY_V1,
    SHIPPED_PSRO_TEAM,
    SHIPPED_SELFPLAY_SPEED_TEAM,
    SHIPPED_SELFPLAY_TEAM,
)

SCRIPTED_REFERENCES = tuple(POLICIES)
"""The scripted laws (``hunting_env.baselines.POLICIES``), the paper's and its variants."""
SHIPPED_TEAMS = {
    "ppo": SHIPPED_POLICY,
    "ppo_v1": SHIPPED_POLICY_V1,
    "ppo_v0": SHIPPED_POLICY_V0,
    "ppo_memory": SHIPPED_MEMORY_TEAM,
    "selfplay": SHIPPED_SELFPLAY_TEAM,
    "selfplay_speed": SHIPPED_SELFPLAY_SPEED_TEAM,
    "psro": SHIPPED_PSRO_TEAM,
}
"""The learned teams the package ships, by the method name their results carry (``ppo`` is the
PPO recipe's seed 3, ``ppo_memory`` its memory recipe's seed 1: the seeds their records name)."""


def reference_options() -> tuple[list[str], list[str]]:
    """The references as ``--policy`` names and ``--learned NAME=FOLDER`` options."""
    learned = [f"{name}={folder}" for name, folder in SHIPPED_TEAMS.items()]
    return list(SCRIPTED_REFERENCES), learned


def reference_names() -> set[str]:
    """The method names of every shipped reference."""
    return {*SCRIPTED_REFERENCES, *SHIPPED_TEAMS}


__all__ = ["SCRIPTED_REFERENCES", "SHIPPED_TEAMS", "reference_names", "reference_options"]
