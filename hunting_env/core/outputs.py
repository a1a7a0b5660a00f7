"""What one step of the batched core takes (``StepParams``) and writes (``StepOutputs``), on
either backend; what ``BatchedHunting.step`` returns (``BatchStep``); the keys of its infos."""

from __future__ import annotations

import functools
import sys
from typing import Any, NamedTuple

import numpy as np

from hunting_env.observe.observation import OBS_DIM

INFO_KEYS = (
    "distance_error",
    "bearing_error",
    "formation_error",
    "captured",
    "is_success",
    "time",
    "collisions",
)
"""Keys of the per-step information, the same at reset and at every step. ``collisions`` is
1 where the pursuer touched an obstacle, a wall or another pursuer during the step, else 0."""
PURSUER_INFO_KEYS = ("distance_error", "bearing_error", "collisions")
"""The keys of :data:`INFO_KEYS` that hold one value per pursuer."""
EPISODE_INFO_KEYS = ("formation_error", "captured", "is_success", "time")
"""The keys of :data:`INFO_KEYS` that hold one value per episode (the others, one per pursuer)."""


class BatchStep(NamedTuple):
    """What one batched step returns; every array has the batch axis first."""

    obs: np.ndarray
    """``(B, n, obs_dim(cfg))`` float32; for auto-reset slots, the new episode's first
    observation."""
    rewards: np.ndarray
    """``(B, n)`` float64."""
    terminated: np.ndarray
    """``(B,)`` bool: the prey was captured (never, with ``terminate_on_capture=False``)."""
    truncated: np.ndarray
    """``(B,)`` bool: ``max_cycles`` steps passed (without capture, where capture ends it)."""
    infos: dict[str, np.ndarray]
    """:data:`INFO_KEYS` to ``(B, n)`` or ``(B,)`` arrays (of the new episode where auto-reset)."""
    final_obs: np.ndarray | None
    """With auto-reset, ``(B, n, obs_dim(cfg))`` last observations of the episodes that ended."""
    final_infos: dict[str, np.ndarray] | None
    """With auto-reset, the infos of the episodes that ended, at their last step."""
    prey_obs: np.ndarray | None = None
    """With ``prey_mode="agent"``, ``(B, prey_obs_dim(n))`` float32 prey observations
    (``prey_observation.py``), of the new episode where auto-reset; else ``None``."""
    prey_rewards: np.ndarray | None = None
    """With ``prey_mode="agent"``, ``(B,)`` float64: ``reward.prey_reward``; else ``None``."""
    final_prey_obs: np.ndarray | None = None
    """With ``prey_mode="agent"`` and auto-reset, the prey's last observations."""


class StepParams(NamedTuple):
    """What a step reads of its configuration, built once per configuration: the numpy step
    reads ``cfg`` by attribute, the compiled step the same fields packed by name."""

    cfg: Any
    """The ``HuntingConfig``."""
    packed: np.ndarray
    """``compiled_step.kernel_params(cfg)``: the fields the compiled loop reads, by name."""
    limits: np.ndarray
    """``(n + 1, 4)``: every body's ``(a_max, omega_max, v_min, v_max)``
    (``HuntingConfig.body_limits``, the prey's row last)."""
    low: np.ndarray
    """``(OBS_DIM,)``: the version-0 observation's lower bounds."""
    high: np.ndarray
    """``(OBS_DIM,)``: its upper bounds."""
    sensed: int
    """How many world fields the step computes (``world_observation.sensed_fields``)."""


class StepOutputs(NamedTuple):
    """The arrays one compiled step writes, allocated by the caller (numba's boxing of
    returned arrays costs more than the step itself at small batches): fresh ones, or those of
    the step before last where nothing else holds them (:meth:`unheld`)."""

    bodies: np.ndarray
    """``(B, n + 1, 4)``: the new state of every body."""
    controls: np.ndarray
    """``(B, n + 1, 2)``: the effective ``(a, omega)`` of the step, per body."""
    random_turn: np.ndarray
    """``(B,)``: the random-turn process after the step."""
    step: np.ndarray
    """``(B,)`` int64: steps taken."""
    hold_steps: np.ndarray
    """``(B,)`` int64: consecutive steps at which the capture condition held."""
    rel: np.ndarray
    """``(B, 6, n)``: ``r, beta, r_dot, tangential, beta_dot, alpha`` (``relative.Relative``),
    episode by episode (the loop writes one episode's at a time; ``BatchedHunting`` reads it
    through a ``(6, B, n)`` view, the numpy path's layout)."""
    err: np.ndarray
    """``(2, B, n)``: distance and bearing errors."""
    obs: np.ndarray
    """``(B, n, OBS_DIM)`` float32: the version-0 observation."""
    rewards: np.ndarray
    """``(B, n)``."""
    captured: np.ndarray
    """``(B,)`` bool: the capture hold time is reached."""
    terminated: np.ndarray
    """``(B,)`` bool: the episode ended (``sim.episode_end``)."""
    truncated: np.ndarray
    """``(B,)`` bool: the episode ran out of time."""
    formation_error: np.ndarray
    """``(B,)``: the team's mean ``reward.formation_error``."""
    success: np.ndarray
    """``(B,)`` bool: the episode has been captured at some step."""
    time: np.ndarray
    """``(B,)``: simulated seconds (``sim.episode_time``)."""
    contacts: np.ndarray
    """``(B, n)`` bool: the pursuers in contact during the step (``world.resolve_contacts``)."""
    world: np.ndarray
    """``(B, n, W)`` float32: the sensed world fields (``world_observation.observe_world``)."""

    def unheld(self) -> bool:
        """Whether nothing but this tuple refers to any of its arrays: no caller keeps one
        of them, a view of one (a view refers to its base) or a state built on them, so a
        step may write into them again. (The count is exact in CPython: the tuple, the loop's
        name and ``getrefcount``'s own argument.)"""
        for array in self:
            if sys.getrefcount(array) > 3:
                return False
        return True

    @classmethod
    def allocate(cls, batch: int, n: int, world: int = 0) -> StepOutputs:
        """Fresh arrays for one step of ``batch`` episodes of ``n`` pursuers that sense
        ``world`` fields (their shapes and dtypes worked out once per size)."""
        return cls._make(
            [np.empty(shape, dtype) for shape, dtype in _output_specs(batch, n, world)]
        )


@functools.lru_cache(maxsize=64)
def _output_specs(batch: int, n: int, world: int) -> tuple[tuple[tuple[int, ...], type], ...]:
    """The shape and dtype of each of :class:`StepOutputs`' arrays, in its order."""
    f, i, b, f32 = np.float64, np.int64, np.bool_, np.float32
    return (
        ((batch, n + 1, 4), f), ((batch, n + 1, 2), f), ((batch,), f), ((batch,), i),
        ((batch,), i), ((batch, 6, n), f), ((2, batch, n), f), ((batch, n, OBS_DIM), f32),
        ((batch, n), f), ((batch,), b), ((batch,), b), ((batch,), b), ((batch,), f),
        ((batch,), b), ((batch,), f), ((batch, n), b), ((batch, n, world), f32),
    )  # fmt: skip


__all__ = ["EPISODE_INFO_KEYS", "INFO_KEYS", "BatchStep", "StepOutputs", "StepParams"]
