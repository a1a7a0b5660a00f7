"""The numpy step of the batched simulator: the reference that the compiled step matches.

:func:`numpy_step` takes and returns what :func:`hunting_env.core.compiled_step.compiled_step`
does, the state, the first captures, the actions and the step's parameters
(:class:`~hunting_env.core.outputs.StepParams`) in, the new state and its
:class:`~hunting_env.core.outputs.StepOutputs` out, so that ``BatchedHunting`` steps either
backend through one call. It composes the model's numpy forms: ``sim.transition`` (eqs. 4-7,
26 and the world's contacts), ``reward.reward``, ``observation.observe`` and the episode's end.
"""

from __future__ import annotations

import numpy as np

from hunting_env.core.outputs import StepOutputs, StepParams
from hunting_env.model.comm import adjacency
from hunting_env.model.dynamics import V
from hunting_env.model.reward import formation_error, reward, slot_distance
from hunting_env.model.sim import (
    HuntingState,
    Measurement,
    episode_end,
    episode_time,
    is_captured,
    is_newly_captured,
    measure,
    transition,
)
from hunting_env.observe.observation import observe
from hunting_env.observe.world_observation import observe_world


def observe_v0(state: HuntingState, meas: Measurement, params: StepParams) -> np.ndarray:
    """The exact version-0 observation ``(B, n, OBS_DIM)`` of ``state``, whose measurement is
    ``meas``: what each pursuer hears of its team follows the communication graph."""
    cfg, pursuers = params.cfg, state.pursuers
    heard = None if cfg.comm_graph == "all" else adjacency(pursuers, cfg)
    return observe(meas, pursuers[..., V], cfg, (params.low, params.high), heard)


def episode_infos(
    state: HuntingState, meas: Measurement, captured: np.ndarray, first_capture: np.ndarray, cfg
) -> tuple[np.ndarray, ...]:
    """Each episode's ``(formation error, captured, success, time)``, as both steps write them
    (the team's mean ``reward.formation_error``; success: captured at some step)."""
    team_error = np.add.reduce(formation_error(meas, cfg), axis=-1) / cfg.n_pursuers
    return team_error, captured, first_capture >= 0, episode_time(state.step, cfg.dt)


def numpy_step(
    state: HuntingState,
    first_capture: np.ndarray,
    actions: np.ndarray,
    prey_actions: np.ndarray,
    params: StepParams,
    outputs: StepOutputs | None = None,
) -> tuple[HuntingState, StepOutputs]:
    """One step of every episode of ``state`` in numpy: the new state and the step's outputs
    (``first_capture`` is updated in place). ``outputs`` is taken for the compiled step's
    signature and not used: numpy makes its arrays as it computes them."""
    cfg = params.cfg
    # reward version 2 pays the decrease of each pursuer's distance from its slot over the step
    previous = slot_distance(measure(state, cfg), cfg) if cfg.reward_version == 2 else None
    new, meas = transition(state, actions, cfg, prey_actions)
    captured = is_captured(new, cfg)
    rewards = reward(meas, actions, is_newly_captured(new, cfg), cfg, new.contacts, previous)
    obs = observe_v0(new, meas, params)
    newly = captured & (first_capture < 0)
    first_capture[newly] = new.step[newly]
    team_error, captured, success, time = episode_infos(new, meas, captured, first_capture, cfg)
    terminated, truncated = episode_end(captured, new.step, cfg)
    pursuers = new.pursuers
    if params.sensed:
        world = observe_world(pursuers, new.obstacles, cfg)
    else:
        world = np.empty(pursuers.shape[:2] + (0,), dtype=np.float32)
    out = StepOutputs(
        new.bodies, new.controls, new.prey_random_turn, new.step, new.hold_steps,
        np.stack(meas.rel, axis=1), np.stack([meas.err_r, meas.err_beta]), obs, rewards,
        captured, terminated, truncated, team_error, success, time, new.contacts, world,
    )  # fmt: skip
    return new, out
