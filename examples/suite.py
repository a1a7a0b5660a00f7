"""What every example reports: its policy's capture rate on the evaluation suite, 100 unseen
episodes a scenario played as ``Hunting-v2`` plays them (``hunting_env.paper.episodes.play``,
the protocol of ``hunting-env evaluate``: capture within the episode's 500 steps)."""

from __future__ import annotations

from hunting_env import HuntingConfig
from hunting_env.config.versions import ENV_VERSIONS
from hunting_env.paper.episodes import play

SUITE = ("straight", "reactive", "reactive_noisy", "random", "paper_case_a", "paper_case_b")
EVAL_SEED = 1_000_000
"""The project's unseen episodes: the examples train on seeds from 0."""


def version_2(scenario: str) -> HuntingConfig:
    """``scenario`` as ``Hunting-v2`` plays it (its observation and reward)."""
    return HuntingConfig.from_scenario(scenario, **ENV_VERSIONS[2])


def capture_rates(predict, episodes: int = 100) -> dict[str, float]:
    """The suite's capture rates of ``predict``, observations ``(B, n, d)`` to actions."""
    return {
        s: float(play(version_2(s), predict, episodes, seed=EVAL_SEED).success.mean())
        for s in SUITE
    }
