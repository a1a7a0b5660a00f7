"""The one frozen, validated configuration of a hunting task, and the named scenarios.

Every parameter of the simulator, the observation, the reward and the episode lives in
:class:`HuntingConfig`, made of the sections of ``hunting_env.config.sections``. Each field is
checked once, against the bounds it declares, then what relates fields; an invalid value raises
a ``ValueError`` that names the field, the value and what is allowed. Derived quantities are
properties, never stored copies.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hunting_env.config.checks import check_relations
from hunting_env.config.fields import check_fields
from hunting_env.config.scenarios import PAPER_SETUP, PAPER_UNBOUNDED, SCENARIOS
from hunting_env.config.sections import (
    CaptureConfig,
    CommConfig,
    FormationConfig,
    ObservationConfig,
    PreyConfig,
    RewardConfig,
    SensingConfig,
    StartConfig,
    TeamConfig,
    WorldConfig,
    check_reward_weights,
)
from hunting_env.config.tasks import TASKS
from hunting_env.model.comm import graph_code
from hunting_env.model.prey import TURN_AND_SPEED


class _SectionView:
    """``cfg.<name>``: the configuration's section ``cls``, made from its fields."""

    def __init__(self, cls: type) -> None:
        self.cls = cls
        self.names = tuple(spec.name for spec in dataclasses.fields(cls))

    def __get__(self, cfg: Any, owner: type | None = None) -> Any:
        if cfg is None:
            return self.cls
        return self.cls(**{name: getattr(cfg, name) for name in self.names})


# The sections are listed last to first: a dataclass takes its bases' fields from the last
# base to the first, so the fields come in the order of SECTIONS.
@dataclass(frozen=True)
class HuntingConfig(
    CommConfig,
    SensingConfig,
    WorldConfig,
    ObservationConfig,
    RewardConfig,
    CaptureConfig,
    StartConfig,
    PreyConfig,
    FormationConfig,
    TeamConfig,
):
    """All parameters of a cooperative hunting task (the model: docs/model.md).

    The fields are those of the sections in :data:`SECTIONS` (``hunting_env.config.sections``),
    by their flat names; each declares its bounds, and each is checked once when the
    configuration is made, then what relates them (``checks.check_relations``). An invalid
    value raises a ``ValueError`` that names the field, the value and what is allowed.
    ``cfg.team``, ``cfg.prey``, ``cfg.capture``, ... are its sections. Lengths are in metres,
    times in seconds, angles in radians.
    """

    team = _SectionView(TeamConfig)
    formation = _SectionView(FormationConfig)
    prey = _SectionView(PreyConfig)
    initial_state = _SectionView(StartConfig)
    capture = _SectionView(CaptureConfig)
    reward = _SectionView(RewardConfig)
    observation = _SectionView(ObservationConfig)
    world = _SectionView(WorldConfig)
    sensing = _SectionView(SensingConfig)
    comm = _SectionView(CommConfig)

    def __post_init__(self) -> None:
        check_fields(self)
        check_relations(self)
        check_reward_weights(self)

    # --- derived quantities -----------------------------------------------------------------
    @functools.cached_property
    def pursuer_limits(self) -> np.ndarray:
        """``(n, 3)``, read-only: each pursuer's ``(a_max, omega_max, v_max)``."""
        limits = np.empty((self.n_pursuers, 3))
        for column, name in enumerate(("a_max", "omega_max", "v_max")):
            limits[:, column] = getattr(self, name)
        limits.setflags(write=False)
        return limits

    @property
    def is_mixed_team(self) -> bool:
        """Whether a limit is given per pursuer (the observation then carries them)."""
        return any(isinstance(getattr(self, n), tuple) for n in ("a_max", "omega_max", "v_max"))

    @property
    def has_world(self) -> bool:
        """Whether obstacles, walls or robot bodies make contacts possible."""
        return self.obstacle_count > 0 or self.arena_half_width > 0.0 or self.robot_radius > 0.0

    @property
    def has_sensing(self) -> bool:
        """Whether noise, delay, dropped measurements, past observations or remembered actions
        change what the pursuers observe (``hunting_env.observe.sensing``)."""
        noisy = any(sigma > 0.0 for _, sigma in self.sensing_noise)
        delayed = self.sensing_delay_range[1] > 0 or self.sensing_dropout_range[1] > 0.0
        return noisy or delayed or self.obs_last_actions > 0 or self.obs_history > 0

    @property
    def sensing_delay_range(self) -> tuple[int, int]:
        """The delays an episode may draw: ``(sensing_delay, sensing_delay_max)``, or
        ``sensing_delay`` twice where the range is off."""
        return self.sensing_delay, max(self.sensing_delay, self.sensing_delay_max)

    @property
    def sensing_dropout_range(self) -> tuple[float, float]:
        """The dropout chances an episode may draw (as :attr:`sensing_delay_range`)."""
        return self.sensing_dropout, max(self.sensing_dropout, self.sensing_dropout_max)

    @property
    def team_reward(self) -> bool:
        """Whether every pursuer is paid the team's mean reward (``reward_sharing="team"``)."""
        return self.reward_sharing == "team"

    @property
    def comm_code(self) -> int:
        """The code of ``comm_graph`` that the compiled step reads (``comm.graph_code``)."""
        return graph_code(self)

    @property
    def episode_duration(self) -> float:
        """Simulated seconds before truncation: ``max_cycles * dt``."""
        return self.max_cycles * self.dt

    @property
    def pursuer_speed_scale(self) -> float:
        """Largest pursuer speed magnitude, ``max(|v_min|, v_max)`` (the team's largest
        ``v_max``): it normalises speeds."""
        return max(abs(self.v_min), float(self.pursuer_limits[:, 2].max()))

    @property
    def prey_controls_speed(self) -> bool:
        """Whether an agent prey accelerates as well as turns (``prey_action="turn_and_speed"``)."""
        return self.prey_action == TURN_AND_SPEED

    @property
    def prey_top_speed(self) -> float:
        """The prey's highest speed: ``prey_v_max`` where an agent prey controls its speed
        (``prey_action="turn_and_speed"``, 0 meaning ``prey_speed``), else ``prey_speed``."""
        if self.prey_controls_speed:
            return max(self.prey_speed, self.prey_v_max)
        return self.prey_speed

    @property
    def speed_scale(self) -> float:
        """Largest possible relative speed, ``max(|v_min|, v_max) + v_p,max``
        (:attr:`prey_top_speed`): it normalises rates."""
        return self.pursuer_speed_scale + self.prey_top_speed

    @property
    def slot_spacing(self) -> float:
        """Angle between neighbouring slots, ``2 pi / n`` (eq. 1, corrected)."""
        return 2.0 * math.pi / self.n_pursuers

    @property
    def capture_hold_steps(self) -> int:
        """Consecutive steps in the capture condition that make a capture: the first, plus
        enough to span ``capture_hold_time``."""
        return 1 + math.ceil(self.capture_hold_time / self.dt - 1e-9)

    @property
    def prey_turn_switch_probability(self) -> float:
        """Chance per step that the random turn is redrawn (Poisson process of the given rate)."""
        return -math.expm1(-self.prey_turn_switch_rate * self.dt)

    @functools.cached_property
    def body_limits(self) -> np.ndarray:
        """``(n + 1, 4)``, read-only: each body's ``(a_max, omega_max, v_min, v_max)``, the
        pursuers' rows first (:attr:`pursuer_limits`, ``v_min``) and the prey's last. The prey
        runs at its constant speed (``v_min = v_max = prey_speed``, eq. 26 steers it up to
        ``prey_omega_max``), which is data here and nowhere code; a prey that controls its
        speed (``prey_action="turn_and_speed"``) has ``(prey_a_max, prey_omega_max, 0,
        prey_top_speed)``."""
        limits = np.empty((self.n_pursuers + 1, 4))
        limits[:-1, [0, 1, 3]] = self.pursuer_limits
        limits[:-1, 2] = self.v_min
        limits[-1] = (0.0, self.prey_omega_max, self.prey_speed, self.prey_speed)
        if self.prey_controls_speed:
            limits[-1] = (self.prey_a_max, self.prey_omega_max, 0.0, self.prey_top_speed)
        # Read-only: cached and shared by every episode of this configuration.
        limits.setflags(write=False)
        return limits

    def replace(self, **changes: Any) -> HuntingConfig:
        """A copy with ``changes`` applied (validated); unknown names raise ``ValueError``."""
        _check_names(changes)
        if "n_pursuers" in changes and "initial_pursuers" not in changes:
            if self.initial_pursuers is not None and changes["n_pursuers"] != self.n_pursuers:
                raise ValueError(
                    f"n_pursuers={changes['n_pursuers']} does not match the "
                    f"{len(self.initial_pursuers)} initial_pursuers of this configuration; "
                    "pass initial_pursuers too, or start from a random-start scenario"
                )
        return dataclasses.replace(self, **changes)

    # --- the paper's experiment (section IV) -------------------------------------------------
    @classmethod
    def paper_case_a(cls, unbounded: bool = False, **changes: Any) -> HuntingConfig:
        """The paper's case A: a straight-running prey from the paper's initial state.

        Pursuer ``i`` takes slot ``i`` (the paper's ``phi_i = 2 pi (i - 1) / n``); pass
        ``slot_assignment="nearest"`` for the assignment of least angular travel instead.
        ``unbounded=True`` lifts the limits the paper does not have (:data:`PAPER_UNBOUNDED`).
        """
        bounds = PAPER_UNBOUNDED if unbounded else {}
        return cls(**{**PAPER_SETUP, **bounds, "prey_mode": "straight", **changes})

    @classmethod
    def paper_case_b(cls, unbounded: bool = False, **changes: Any) -> HuntingConfig:
        """The paper's case B: the reactive prey of eq. 26 from the paper's initial state
        (slots and ``unbounded`` as in :meth:`paper_case_a`)."""
        bounds = PAPER_UNBOUNDED if unbounded else {}
        return cls(**{**PAPER_SETUP, **bounds, "prey_mode": "reactive", **changes})

    @classmethod
    def from_scenario(cls, name: str, **changes: Any) -> HuntingConfig:
        """The named scenario of :data:`SCENARIOS` or benchmark task of
        ``hunting_env.config.tasks.TASKS``, with ``changes`` applied."""
        if name in TASKS:
            changes = {**TASKS[name].changes, **changes}
            name = TASKS[name].scenario
        if name not in SCENARIOS:
            raise ValueError(
                f"unknown scenario {name!r}; allowed: {sorted(SCENARIOS)} or a benchmark task "
                f"({', '.join(TASKS)})"
            )
        _check_names(changes)
        return cls(**{**SCENARIOS[name], **changes})


def make_config(
    config: HuntingConfig | None, scenario: str | None, overrides: dict
) -> HuntingConfig:
    """The configuration an environment is built with: a base ``config`` or a ``scenario``
    name, with ``overrides`` (``HuntingConfig`` fields), validated."""
    if config is not None and scenario is not None:
        raise ValueError("pass either config or scenario, not both")
    if config is not None and not isinstance(config, HuntingConfig):
        raise ValueError(f"config must be a HuntingConfig, got {type(config).__name__}")
    if scenario is not None:
        return HuntingConfig.from_scenario(scenario).replace(**overrides)
    return (config or HuntingConfig()).replace(**overrides)


def field_names() -> set[str]:
    """The names of every :class:`HuntingConfig` field."""
    return {f.name for f in dataclasses.fields(HuntingConfig)}


def _check_names(changes: dict[str, Any]) -> None:
    unknown = sorted(set(changes) - field_names())
    if unknown:
        raise ValueError(
            f"unknown HuntingConfig field(s) {unknown}; allowed: {sorted(field_names())}"
        )


_dataclass_init = HuntingConfig.__init__


@functools.wraps(_dataclass_init)
def _init_with_named_errors(self: HuntingConfig, *args: Any, **kwargs: Any) -> None:
    # The generated __init__ raises a bare TypeError for a misspelt name; say what is allowed.
    _check_names(kwargs)
    _dataclass_init(self, *args, **kwargs)


HuntingConfig.__init__ = _init_with_named_errors  # type: ignore[method-assign]
