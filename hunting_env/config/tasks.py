"""The benchmark's tasks and suites, as data (docs/benchmark/README.md).

A task is a frozen configuration (a scenario and its changes) with its test seeds, its episode
count and its metrics; a suite is a versioned list of tasks: the tiers ``easy``, ``medium`` and
``hard``, and the tracks ``sensing``, ``adversary``, ``world`` and ``generalisation``. Every
version of a suite stays playable (:data:`SUITE_VERSIONS`); :data:`SUITES` holds the current
ones. A task's name is also a configuration's name: ``HuntingConfig.from_scenario``,
``hunting_env.parallel_env(task=...)`` and ``hunting-env train --task`` take it.

A change to a task, a suite's list or a default that a task's configuration inherits changes
the suite's content hash (``hunting_env.config.suites.suite_hash``), which a test pins: such a
change comes with a new suite version, so that results of two versions are never compared.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from hunting_env.config.scenarios import SENSOR_NOISE, WORLD_SCENARIOS

TEST_SEED = 10_000_000
"""The benchmark's test episodes are seeded from here on: disjoint from training seeds (below
1,000,000), from the validation episodes (2,000,000 on) and from the evaluation suite's
(1,000,000 on), which earlier choices among runs have seen."""
CALIBRATION_SEED = 20_000_000
"""From version 2 on, a tier is calibrated on episodes seeded from here (disjoint from the test
episodes and from every range above), then reported on its test episodes."""
SEED_SETS = ("test", "calibration")
"""The episodes a suite is played on: its tasks' test seeds (results, the leaderboard), or the
suite's calibration seed (the calibration of a tier, version 2 on)."""
METRICS = ("capture", "clean_capture", "hold", "capture_time", "collisions")
"""What a task reports: the capture rate, capture without any contact, the fraction of the
10 s after capture the ring is held, the capture time, and the contacts per episode."""


@dataclass(frozen=True)
class Task:
    """One benchmark task: a scenario with its changes, and how it is played."""

    scenario: str
    """The scenario it starts from (``hunting_env.config.scenarios.SCENARIOS``)."""
    changes: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    """``HuntingConfig`` fields set on the scenario."""
    summary: str = ""
    """One line on what the task tests."""
    episodes: int = 100
    """Seeded test episodes (one for a deterministic task)."""
    test_seed: int = TEST_SEED
    """The first test episode's seed."""
    metrics: tuple[str, ...] = METRICS
    prey: str = ""
    """A shipped learned prey by name (``hunting_env/training/shipped/<prey>``) that plays the
    agent ``prey_0`` of the task's configuration (``prey_mode="agent"``, with that prey's
    observation and action among the changes); empty for the scenario's own prey."""


def task(scenario: str, summary: str, episodes: int = 100, prey: str = "", **changes: Any) -> Task:
    """A :class:`Task` with its changes frozen; a ``prey`` task makes its prey the agent."""
    if prey:
        changes = {"prey_mode": "agent", **changes}
    return Task(scenario, MappingProxyType(dict(changes)), summary, episodes, prey=prey)


LEARNED_PREY = {"prey_obs_version": 1, "prey_action": "turn_and_speed"}
"""The observation and action of the shipped preys that play a task (``prey_fast_v1``,
``prey_speed_v1``): one policy for every team size, its speed its own."""


ARENA_OBSTACLES = {
    name: WORLD_SCENARIOS["obstacles"][name] for name in ("obstacle_count", "obs_obstacles")
}
"""The obstacles scenario's 8 obstacles (and 3 observed), for the arena."""
FAST_PREY = {20.0: {}, 24.0: {"capture_hold_time": 0.3}, 26.0: {"capture_hold_time": 0.3}}
"""The fast preys' speeds and what each changes besides: above 23.8 m/s no team can hold a
ring for the default 1 s (``model.reach.ring_hold_speed_bound``), so the faster preys count a
ring held for 0.3 s."""


def _noise(factor: float) -> dict[str, float]:
    """``factor`` times the ``noisy_sensing`` scenario's noise on every measured field."""
    return {name: factor * sigma for name, sigma in SENSOR_NOISE.items()}


def _fast_prey_tasks() -> dict[str, Task]:
    tasks = {}
    for world, obstacles in (("arena", {}), ("arena-obstacles", ARENA_OBSTACLES)):
        for speed, own in FAST_PREY.items():
            hold = f", a {own['capture_hold_time']:g} s hold" if own else ""
            tasks[f"{world}-prey-{speed:g}"] = task(
                "arena",
                f"the reactive prey at {speed:g} m/s ({speed / 20:g}x the team's top speed) in "
                f"the 300 m arena{' with 8 obstacles' if obstacles else ''}{hold}",
                prey_speed=speed, **obstacles, **own,
            )  # fmt: skip
    return tasks


FAST_PREY_TASKS = _fast_prey_tasks()
"""The arena's fast preys, with and without obstacles, by name."""
TASKS: dict[str, Task] = {
    # the paper and the scripted law's home ground
    "paper-case-a": task("paper_case_a", "the paper's case A: a straight prey", episodes=1),
    "paper-case-b": task("paper_case_b", "the paper's case B: a reactive prey", episodes=1),
    "straight": task("straight", "a straight prey from random starts"),
    "reactive": task("reactive", "the reactive prey from random starts"),
    "reactive-n8": task("reactive", "the reactive prey, eight pursuers", n_pursuers=8),
    "reactive-delay-1": task("reactive", "measurements 0.1 s old", sensing_delay=1),
    "reactive-prey-12": task("reactive", "the reactive prey at 12 m/s", prey_speed=12.0),
    "straight-delay-3": task(
        "straight", "a straight prey, measurements 0.3 s old", sensing_delay=3
    ),
    "straight-obstacles": task(
        "obstacles", "a straight prey among 8 obstacles", prey_mode="straight"
    ),
    "obstacles": task("obstacles", "8 obstacles, contacts counted"),
    "arena": task("arena", "the walled 300 m arena"),
    "ring-comm": task("ring_comm", "six pursuers, each hearing its two neighbours"),
    "mixed-team": task("mixed_team", "two fast and two slow robots"),
    # beyond the law, within reach of learning
    "reactive-noisy": task("reactive_noisy", "a prey that turns at random besides fleeing"),
    "random": task("random", "a prey that turns at random"),
    "six-pursuers": task("six_pursuers", "the reactive prey, six pursuers"),
    "fast-prey": task("fast_prey", "the noisy prey at 14 m/s"),
    "reactive-noisy-n8": task("reactive_noisy", "the noisy prey, eight pursuers", n_pursuers=8),
    "reactive-delay-2": task("reactive", "measurements 0.2 s old", sensing_delay=2),
    "reactive-delay-3": task("reactive", "measurements 0.3 s old", sensing_delay=3),
    "delayed": task("delayed", "measurements 0.3 s old, a fifth of them lost"),
    "reactive-dropout-0.8": task("reactive", "four measurements in five lost", sensing_dropout=0.8),
    "noisy-sensing": task("noisy_sensing", "noisy sensors on every measured field"),
    "reactive-prey-16": task("reactive", "the reactive prey at 16 m/s", prey_speed=16.0),
    "random-n7": task("random", "the random prey, seven pursuers", n_pursuers=7),
    "fast-prey-delay-2": task(
        "fast_prey", "the 14 m/s noisy prey, measurements 0.2 s old", sensing_delay=2
    ),  # fmt: skip
    "ring-comm-delay-2": task(
        "ring_comm", "the ring of six, measurements 0.2 s old", sensing_delay=2
    ),  # fmt: skip
    "reactive-noisy-delay-2": task(
        "reactive_noisy", "the noisy prey, measurements 0.2 s old", sensing_delay=2
    ),
    "noisy-sensing-x5": task(
        "reactive", "five times the noisy sensors' noise", sensing_noise=_noise(5.0)
    ),
    # where every reference fails most of the time
    "noisy-sensing-x7": task(
        "reactive", "seven times the noisy sensors' noise", sensing_noise=_noise(7.0)
    ),
    "mixed-team-prey-14.5": task("mixed_team", "the mixed team, a 14.5 m/s prey", prey_speed=14.5),
    "reactive-prey-19": task("reactive", "the reactive prey at 19 m/s", prey_speed=19.0),
    **FAST_PREY_TASKS,
    "arena-prey-21": task(
        "arena",
        "the reactive prey at 21 m/s (1.05x the team's top speed) in the 300 m arena",
        prey_speed=21.0,
    ),  # fmt: skip
    "arena-prey-20-noise-x3": task(
        "arena",
        "the 20 m/s prey in the arena, three times the noisy sensors' noise",
        prey_speed=20.0,
        sensing_noise=_noise(3.0),
    ),  # fmt: skip
    "noisy-sensing-x5-delay-2": task(
        "reactive",
        "five times the noisy sensors' noise, measurements 0.2 s old",
        sensing_noise=_noise(5.0),
        sensing_delay=2,
    ),  # fmt: skip
    # learned preys (a task's ``prey``)
    "reactive-learned-prey-speed": task(
        "reactive",
        "a learned prey that controls its speed up to 10 m/s (prey_speed_v1: it escapes by "
        "stopping)",
        prey="prey_speed_v1",
        **LEARNED_PREY,
    ),
    "arena-learned-prey-20": task(
        "arena",
        "a learned prey as fast as the team, 20 m/s, in the 300 m arena (prey_fast_v1)",
        prey="prey_fast_v1",
        prey_speed=20.0,
        **LEARNED_PREY,
    ),
    "arena-learned-prey-20-n6": task(
        "arena",
        "six pursuers against the learned 20 m/s prey in the 300 m arena (prey_fast_v1)",
        prey="prey_fast_v1",
        prey_speed=20.0,
        n_pursuers=6,
        **LEARNED_PREY,
    ),
}
"""Every benchmark task by name."""


@dataclass(frozen=True)
class Suite:
    """A versioned list of tasks."""

    version: int
    tasks: tuple[str, ...]
    summary: str
    calibration_seed: int | None = None
    """The first calibration episode's seed (:data:`CALIBRATION_SEED`) for a tier calibrated on
    episodes of its own (version 2 on); ``None`` for the tiers of version 1, calibrated on their
    test episodes, and for the tracks, which are not calibrated."""


@dataclass(frozen=True)
class WorstCase:
    """The best-response protocol behind the leaderboard's worst-case column: a prey trained by
    PPO against the frozen team alone (``hunting-env evaluate --best-response``) for
    ``prey_steps`` steps, one prey per seed, then the team's capture against each prey on
    ``episodes`` episodes seeded from ``first_seed``; the worst case is the lowest of them."""

    scenario: str
    changes: MappingProxyType
    prey_steps: int
    prey_seeds: tuple[int, ...]
    episodes: int
    first_seed: int

    def options(self) -> dict[str, Any]:
        """The protocol as the best-response command's options (``--budget``, ``--seeds``,
        ``--scenario``, ``--episodes``, ``--seed-base``, ``--set``), as its results record them."""
        return {
            "budget": self.prey_steps,
            "seeds": list(self.prey_seeds),
            "scenario": self.scenario,
            "episodes": self.episodes,
            "seed_base": self.first_seed,
            "set": [f"{name}={value}" for name, value in self.changes.items()],
        }


WORST_CASE = WorstCase(
    scenario="reactive",
    changes=MappingProxyType({"prey_action": "turn_and_speed", "prey_obs_version": 1}),
    prey_steps=10_000_000,
    prey_seeds=(0, 1, 2),
    episodes=100,
    first_seed=9_100_000,
)
"""The worst-case protocol of the tiers from version 2 on (part of their content): the prey that
controls its speed, which escapes every team but the PSRO one by stopping or crawling
(docs/environments/prey.md)."""


TIERS = ("easy", "medium", "hard")
"""The tiers, calibrated against every reference the project ships (docs/benchmark/README.md,
"Calibration"): easy, the scripted law captures at least 90%; medium, the law below 90% and the
best reference at least 95%; hard, every reference below 60% on every task, each task shown
solvable. From version 2 on, the rule holds on the calibration episodes and the test episodes."""
EASY_TASKS = (
    "paper-case-a",
    "paper-case-b",
    "straight",
    "reactive",
    "reactive-prey-12",
    "reactive-delay-1",
    "straight-delay-3",
    "straight-obstacles",
)
EASY = "the scripted law's home ground: the paper's cases, the reactive prey, a little delay"
MEDIUM = "beyond the law, within reach of learning: erratic preys, larger teams, late sensing"
HARD = "where every reference fails most of the time, yet some policy succeeds"
TIERS_V1: dict[str, Suite] = {
    "easy": Suite(1, EASY_TASKS, EASY),
    "medium": Suite(
        1,
        (
            "reactive-noisy",
            "random",
            "six-pursuers",
            "fast-prey",
            "reactive-noisy-n8",
            "reactive-delay-2",
            "delayed",
            "reactive-noisy-delay-2",
            "arena",
            "ring-comm",
        ),  # fmt: skip
        MEDIUM,
    ),
    "hard": Suite(
        1,
        ("noisy-sensing-x7", "mixed-team-prey-14.5", "arena-prey-20", "arena-obstacles-prey-20"),
        HARD,
    ),
}
"""The tiers of version 1, calibrated on their test episodes and without the feed-forward law
and the shipped teams: the law captured ``reactive-delay-2`` 84% on its test episodes and 97% on
the calibration episodes, and ``cooperative_feedforward`` three of the four hard tasks 68-92%."""
SUITES: dict[str, Suite] = {
    "easy": Suite(2, EASY_TASKS, EASY, CALIBRATION_SEED),
    "medium": Suite(
        2,
        tuple(name for name in TIERS_V1["medium"].tasks if name != "reactive-delay-2"),
        MEDIUM,
        CALIBRATION_SEED,
    ),
    "hard": Suite(
        2,
        (
            "noisy-sensing-x7",
            "noisy-sensing-x5-delay-2",
            "arena-prey-21",
            "arena-prey-20-noise-x3",
            "arena-learned-prey-20-n6",
        ),  # fmt: skip
        HARD,
        CALIBRATION_SEED,
    ),
    "sensing": Suite(
        1,
        (
            "reactive-delay-1",
            "reactive-delay-2",
            "reactive-delay-3",
            "delayed",
            "reactive-dropout-0.8",
            "noisy-sensing",
            "noisy-sensing-x5",
            "noisy-sensing-x7",
            "reactive-noisy-delay-2",
            "fast-prey-delay-2",
            "ring-comm-delay-2",
        ),  # fmt: skip
        "late, lost and noisy measurements",
    ),
    "adversary": Suite(
        2,
        (
            "reactive-prey-16",
            "reactive-prey-19",
            *FAST_PREY_TASKS,
            "reactive-learned-prey-speed",
            "arena-learned-prey-20",
        ),
        "preys as fast as the team and faster, in the open and in the arena, and learned preys "
        "(version 2 added the learned preys)",
    ),
    "world": Suite(
        1,
        (
            "obstacles",
            "arena",
            "ring-comm",
            "mixed-team",
            "mixed-team-prey-14.5",
            "arena-obstacles-prey-20",
        ),  # fmt: skip
        "obstacles, walls, local communication and a mixed team",
    ),
    "generalisation": Suite(
        1,
        ("reactive-n8", "reactive-noisy-n8", "random-n7", "reactive-prey-12", "reactive-prey-16"),
        "team sizes and prey speeds outside the training mixture (3-6 pursuers, 10 and 14 m/s)",
    ),
}
"""Every suite by name, at its current version: the tiers, then the tracks."""
SUITE_VERSIONS: dict[str, dict[int, Suite]] = {
    name: {**({1: TIERS_V1[name]} if name in TIERS_V1 else {}), suite.version: suite}
    for name, suite in SUITES.items()
}
"""Every suite by name and version: the tiers of version 1 beside the current ones."""

__all__ = [
    "CALIBRATION_SEED",
    "METRICS",
    "SEED_SETS",
    "SUITES",
    "SUITE_VERSIONS",
    "TASKS",
    "TEST_SEED",
    "TIERS",
    "WORST_CASE",
    "Suite",
    "WorstCase",
    "Task",
    "task",
]
