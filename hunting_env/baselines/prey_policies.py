"""The scripted prey as prey-side policies: what a learned prey is compared with.

With ``prey_mode="agent"`` the prey is the agent ``prey_0``. These policies act through its
observation (``hunting_env.observe.prey_observation``) and its action (its normalised turn rate,
shape ``(..., 1)``), as the built-in prey behaviours act inside the simulator
(``hunting_env.model.prey``): ``straight`` (paper case A), ``reactive`` (eq. 26, case B),
``random`` turns and ``reactive_noisy`` (eq. 26 plus random turns). Each is a batched callable
``prey_obs (B, d) -> (B, 1)`` float32; the tests show that each reproduces its built-in mode's
episodes. Where the prey controls its speed (``prey_action="turn_and_speed"``) they return
``(B, 2)``, full acceleration and the same turn rate: they flee at the prey's top speed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from hunting_env.baselines.registry import Pool, refuse_run_folder
from hunting_env.config import HuntingConfig
from hunting_env.core.validation import batch_actions
from hunting_env.model.noise import counter_uniform
from hunting_env.model.prey import update_random_turn
from hunting_env.model.relative import R_EPS
from hunting_env.observe.prey_observation import (
    BEARING_COS,
    BEARING_SIN,
    DISTANCE,
    blocks_end,
    prey_layout,
    prey_obs_dim,
    prey_observes_world,
    pursuer_blocks,
    world_threat_vector,
)
from hunting_env.observe.prey_team_summary import TEAM_FIELDS, team_threat_vector


def check_prey_observations(obs: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """``obs`` as float64 ``(B, prey_obs_dim(**prey_layout(cfg)))`` (``2 + 7 n``, one more
    where the prey controls its speed, 3 more where it observes the world); ``ValueError``
    naming the shape allowed."""
    dim = prey_obs_dim(**prey_layout(cfg))
    raw = np.asarray(obs)
    if raw.ndim != 2 or raw.shape[1] != dim:
        raise ValueError(f"prey observations have shape {raw.shape}; allowed: (B, {dim})")
    return batch_actions(raw, raw.shape, "prey observations")


def _as_action(omega: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """Turn rates ``(B,)`` in rad/s as normalised prey actions ``(B, 1)`` float32; where the
    prey controls its speed (``prey_action="turn_and_speed"``), ``(B, 2)`` with full
    acceleration first: a scripted prey flees at its top speed."""
    turn = np.zeros(omega.shape[0])
    if cfg.prey_omega_max > 0:
        turn = np.clip(omega, -cfg.prey_omega_max, cfg.prey_omega_max) / cfg.prey_omega_max
    if cfg.prey_controls_speed:
        return np.stack([np.ones_like(turn), turn], axis=-1).astype(np.float32)
    return turn[:, None].astype(np.float32)


def threat_bearing(obs: np.ndarray, cfg: HuntingConfig) -> np.ndarray:
    """Eq. 26's direction ``angle(sum_i r_i / r_i^2)`` relative to the prey's heading, ``(B,)``,
    from prey observations: ``r_i = p_prey - p_i`` is ``-r_i (cos, sin)(b_i)`` in the prey's
    frame, and the distance is rebuilt as ``r = r0 f / (1 - f)``."""
    layout = prey_layout(cfg)
    end = blocks_end(layout)
    if layout["version"] == 1:  # the team summary holds eq. 26's sum over every pursuer
        x, y = np.moveaxis(
            team_threat_vector(obs[..., end : end + len(TEAM_FIELDS)], cfg.r0), -1, 0
        )
    else:
        blocks = pursuer_blocks(obs[..., :end])
        f = blocks[..., DISTANCE]
        r = np.maximum(cfg.r0 * f / np.maximum(1.0 - f, 1e-12), R_EPS)
        x = -(blocks[..., BEARING_COS] / r).sum(axis=-1)
        y = -(blocks[..., BEARING_SIN] / r).sum(axis=-1)
    if prey_observes_world(cfg):  # the obstacles and walls near the prey, as eq. 26 counts them
        world = world_threat_vector(obs, cfg)
        x, y = x + world[..., 0], y + world[..., 1]
    return np.arctan2(y, x)


@dataclass
class RandomTurns:
    """The model's random-turn process, one per row of the batch: at each step the turn rate is
    redrawn uniformly from ``[-prey_turn_rate, prey_turn_rate]`` with the configuration's switch
    probability, and kept otherwise (``prey.update_random_turn``).

    The uniforms come from counter-based noise of per-row keys: from ``seed`` by default, or
    given to :meth:`start` (an episode's own keys and initial turn reproduce its built-in
    random turns).
    """

    config: HuntingConfig
    seed: int | None = None
    keys: np.ndarray | None = field(default=None, repr=False)
    turn: np.ndarray | None = field(default=None, repr=False)
    step: int = 0

    def start(self, keys: np.ndarray, initial_turn: np.ndarray) -> None:
        """Restart the process with per-row ``keys (B,)`` uint64 and ``initial_turn (B,)``."""
        self.keys = np.asarray(keys, dtype=np.uint64)
        self.turn = np.asarray(initial_turn, dtype=np.float64).copy()
        self.step = 0

    def __call__(self, batch: int) -> np.ndarray:
        """The turn rates ``(batch,)`` of the next step (the process starts from ``seed`` on
        the first call, and again whenever the batch size changes)."""
        if self.keys is None or self.keys.shape != (batch,):
            rng = np.random.default_rng(self.seed)
            keys = rng.integers(0, np.iinfo(np.uint64).max, batch, dtype=np.uint64)
            self.start(keys, self.config.prey_turn_rate * (2.0 * rng.random(batch) - 1.0))
        steps = np.full(batch, self.step)
        self.turn = update_random_turn(
            self.turn,
            counter_uniform(self.keys, steps, 0),
            counter_uniform(self.keys, steps, 1),
            self.config.prey_turn_switch_probability,
            self.config.prey_turn_rate,
        )
        self.step += 1
        return self.turn


@dataclass
class StraightPrey:
    """Runs straight: turn rate 0 (paper case A)."""

    config: HuntingConfig

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = check_prey_observations(obs, self.config)
        return _as_action(np.zeros(obs.shape[0]), self.config)


@dataclass
class ReactivePrey:
    """Eq. 26: ``omega_p = K_omega wrap(angle(sum_i r_i / r_i^2) - theta_p)``, bounded by
    ``prey_omega_max``; with ``random_turns`` the random-turn process is added first, as in
    the ``reactive_noisy`` mode."""

    config: HuntingConfig
    random_turns: RandomTurns | None = None

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = check_prey_observations(obs, self.config)
        omega = self.config.prey_k_omega * threat_bearing(obs, self.config)
        if self.random_turns is not None:
            omega = omega + self.random_turns(obs.shape[0])
        return _as_action(omega, self.config)


@dataclass
class RandomTurnPrey:
    """Random turns only (the ``random`` mode)."""

    config: HuntingConfig
    random_turns: RandomTurns

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = check_prey_observations(obs, self.config)
        return _as_action(self.random_turns(obs.shape[0]), self.config)


PREY_POLICIES: dict[str, Callable[..., Callable[[np.ndarray], np.ndarray]]] = {
    "straight": StraightPrey,
    "reactive": ReactivePrey,
    "reactive_noisy": lambda config, seed=0: ReactivePrey(config, RandomTurns(config, seed)),
    "random": lambda config, seed=0: RandomTurnPrey(config, RandomTurns(config, seed)),
}
"""The scripted prey by the name of the built-in mode each one plays; each takes the task's
``HuntingConfig`` (and a seed, for those with random turns: 0 unless given)."""


PreyPolicy = Callable[[np.ndarray], np.ndarray]
"""Prey observations ``(B, 2 + 7 n)`` to normalised turn rates ``(B, 1)``."""


def scripted_prey(prey: str | PreyPolicy, config: HuntingConfig) -> PreyPolicy:
    """The prey ``prey``: a key of :data:`PREY_POLICIES`, a batched callable itself, or
    several names, comma-separated, as a ``baselines.registry.Pool``. A ``train --side prey`` run's
    folder is loaded above the environments (``hunting_env.training.runs.resolve.prey_policy``)."""
    if callable(prey):
        return prey
    if isinstance(prey, str) and "," in prey:
        return Pool([scripted_prey(spec, config) for spec in prey.split(",")])
    if isinstance(prey, str) and prey in PREY_POLICIES:
        return PREY_POLICIES[prey](config)
    if isinstance(prey, str):
        refuse_run_folder(prey, "prey", "prey_policy")
    raise ValueError(
        f"prey={prey!r} is invalid; allowed: {sorted(PREY_POLICIES)} or a callable "
        "prey_obs (B, d) -> turn rates (B, 1) (a prey's run folder: "
        "hunting_env.training.runs.resolve.prey_policy)"
    )


__all__ = [
    "PREY_POLICIES",
    "scripted_prey",
    "RandomTurnPrey",
    "RandomTurns",
    "ReactivePrey",
    "StraightPrey",
    "threat_bearing",
]
