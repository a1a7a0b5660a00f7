"""Run scripted policies through the batched core and record what the paper plots.

``record_episode`` keeps the time series of one episode (positions, errors, headings, controls
and the Lyapunov functions of eqs. 20 and 24); ``play`` plays many seeded episodes at once and
scores each (capture, the hold after it, errors, effort), the one loop that the evaluation
suite and ``run_batch``'s summaries use. Both step through ``hunting_env.BatchedHunting``, the
same core as the PettingZoo environment.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines.lyapunov import LyapunovGains
from hunting_env.baselines.memory import start_episodes
from hunting_env.core.validation import batch_actions
from hunting_env.model.dynamics import THETA, wrap_angle
from hunting_env.model.sim import capture_condition
from hunting_env.observe.prey_observation import prey_observed_by

Policy = Callable[[np.ndarray], np.ndarray]


@dataclass
class EpisodeRecord:
    """Time series of one episode; ``T`` samples from ``t = 0``, pursuer axis ``n``."""

    time: np.ndarray  # (T,)
    positions: np.ndarray  # (T, n + 1, 2), the prey last
    headings: np.ndarray  # (T, n + 1)
    err_r: np.ndarray  # (T, n)
    err_beta: np.ndarray  # (T, n)
    r_dot: np.ndarray  # (T, n)
    beta_dot: np.ndarray  # (T, n)
    accel: np.ndarray  # (T, n): effective acceleration applied over the step ending at t
    omega: np.ndarray  # (T, n)
    saturated: np.ndarray  # (T,) bool: some pursuer's action hit a limit on the step ending at t
    in_tolerance: np.ndarray  # (T,) bool: the environment's capture condition holds at t
    captured_at: float | None  # time of capture by the environment's test, if any

    def lyapunov_individual(self, gains: LyapunovGains) -> np.ndarray:
        """``V_i = 1/2 e_i1^T l1 e_i1 + 1/2 e_i2^T e_i2`` (eq. 20), ``(T, n)``."""
        l1 = np.asarray(gains.lambda1)
        e1 = np.stack([self.err_r, self.err_beta], axis=-1)
        e2 = np.stack([self.r_dot, self.beta_dot], axis=-1)
        return 0.5 * (e1 * e1 * l1).sum(-1) + 0.5 * (e2 * e2).sum(-1)

    def lyapunov_team(self, gains: LyapunovGains) -> np.ndarray:
        """The team's ``V`` of eq. 24, ``(T,)``, with the gains as diagonal weights."""
        l1, l3 = np.asarray(gains.lambda1), np.asarray(gains.lambda3)
        e1 = np.stack([self.err_r, self.err_beta], axis=-1)  # (T, n, 2)
        e2 = np.stack([self.r_dot, self.beta_dot], axis=-1)
        total = e1.sum(axis=1)
        d1 = e1[:, :, None] - e1[:, None, :]
        d2 = e2[:, :, None] - e2[:, None, :]
        return (
            0.5 * (e1 * e1 * l1).sum((1, 2))
            + 0.5 * (total * total * l3).sum(-1)
            + 0.5 * (e2 * e2).sum((1, 2))
            + 0.5 * (d1 * d1 * l1).sum((1, 2, 3))
            + 0.5 * (d2 * d2).sum((1, 2, 3))
        )


def record_episode(cfg: HuntingConfig, policy: Policy, seed: int = 0) -> EpisodeRecord:
    """Play one episode of ``cfg`` with ``policy`` to its end and record it.

    ``captured_at`` is the environment's own capture time (``infos["is_success"]`` first
    true), so with ``terminate_on_capture=False`` the record goes on past the capture."""
    sim = BatchedHunting(cfg, num_envs=1, seed=seed)
    obs = sim.reset()
    start_episodes(policy, np.ones(1, dtype=bool))
    rows: dict[str, list] = {
        key: [] for key in ("pos", "head", "er", "eb", "rd", "bd", "a", "w", "sat", "in")
    }
    captured_at = None

    def sample(saturated: bool) -> None:
        state, m = sim.state, sim.measurement
        rows["pos"].append(state.bodies[0, :, :2].copy())
        rows["head"].append(state.bodies[0, :, THETA].copy())
        rows["er"].append(m.err_r[0].copy())
        rows["eb"].append(m.err_beta[0].copy())
        rows["rd"].append(m.rel.r_dot[0].copy())
        rows["bd"].append(m.rel.beta_dot[0].copy())
        rows["a"].append(state.controls[0, :-1, 0].copy())
        rows["w"].append(state.controls[0, :-1, 1].copy())
        rows["sat"].append(saturated)
        rows["in"].append(bool(capture_condition(m, cfg)[0]))

    sample(False)
    for _ in range(cfg.max_cycles):
        actions = batch_actions(policy(obs[0]), (cfg.n_pursuers, 2), "the policy's actions")
        out = sim.step(actions[None])
        obs = out.obs
        sample(bool((np.abs(actions) >= 1.0).any()))
        if out.infos["is_success"][0] and captured_at is None:
            captured_at = float(out.infos["time"][0])
        if out.terminated[0] or out.truncated[0]:
            break
    return EpisodeRecord(
        time=np.arange(len(rows["pos"])) * cfg.dt,
        positions=np.array(rows["pos"]),
        headings=np.array(rows["head"]),
        err_r=np.array(rows["er"]),
        err_beta=np.array(rows["eb"]),
        r_dot=np.array(rows["rd"]),
        beta_dot=np.array(rows["bd"]),
        accel=np.array(rows["a"]),
        omega=np.array(rows["w"]),
        saturated=np.array(rows["sat"]),
        in_tolerance=np.array(rows["in"]),
        captured_at=captured_at,
    )


def settling_time(time: np.ndarray, inside: np.ndarray) -> float | None:
    """The first time from which ``inside (T,)`` holds to the end; ``None`` if it never does."""
    if not inside[-1]:
        return None
    outside = np.flatnonzero(~inside)
    return float(time[0] if outside.size == 0 else time[outside[-1] + 1])


def heading_error(record: EpisodeRecord) -> np.ndarray:
    """``(T, n)``: each pursuer's heading minus the prey's, wrapped."""
    return wrap_angle(record.headings[:, :-1] - record.headings[:, -1:])


HOLD_SECONDS = 10.0
"""After capture the episode runs on this long; the hold metric is the fraction of it spent
with the whole team within the capture tolerances."""


@dataclass
class EpisodeScores:
    """Per-episode results of one policy instance on one scenario."""

    success: np.ndarray
    capture_time: np.ndarray  # NaN where not captured
    hold: np.ndarray  # fraction of the HOLD_SECONDS after capture in tolerance; NaN if none
    formation_error: np.ndarray  # mean over the episode's steps up to capture or time-out
    final_error: np.ndarray  # at capture or time-out
    final_err_r: np.ndarray  # mean over pursuers of |e_r| (m) at capture or time-out
    final_err_beta: np.ndarray  # the same for |e_beta| (rad)
    effort: np.ndarray
    collisions: (
        np.ndarray
    )  # pursuer-steps in contact (infos["collisions"]) up to capture or time-out
    clean_success: np.ndarray  # captured with no contact (collisions == 0) up to capture


def play(
    cfg: HuntingConfig,
    policy,
    episodes: int,
    seed: int = 0,
    hold_seconds: float = HOLD_SECONDS,
    prey_policy: Policy | None = None,
) -> EpisodeScores:
    """Play ``episodes`` seeded episodes of ``cfg`` at once with a batched ``policy``; with
    ``prey_policy`` (prey observations ``(B, d)`` to turn rates ``(B, 1)``), the prey is an
    agent (``prey_mode="agent"``) that it steers.

    Success is capture within ``cfg.max_cycles`` steps, as in the environment. The episodes
    do not end there: each runs on for ``hold_seconds`` after its capture (with
    ``terminate_on_capture=False``, which changes nothing else), and the hold metric counts
    the steps of that window at which every pursuer is within the capture tolerances.
    """
    window = max(1, round(hold_seconds / cfg.dt))
    limit = cfg.max_cycles
    if prey_policy is not None:  # a learned prey observes and acts as it was trained to
        cfg = prey_observed_by(prey_policy, cfg.replace(prey_mode="agent"))
    sim = BatchedHunting(
        cfg.replace(terminate_on_capture=False, max_cycles=limit + window),
        num_envs=episodes,
        seed=seed,
    )
    obs = sim.reset()
    start_episodes(policy, np.ones(episodes, dtype=bool))  # policies with memory forget
    start_episodes(prey_policy, np.ones(episodes, dtype=bool))
    live = np.ones(episodes, dtype=bool)  # before capture, within the time limit
    steps = np.zeros(episodes)
    error_sum = np.zeros(episodes)
    effort_sum = np.zeros(episodes)
    collisions = np.zeros(episodes)
    capture_step = np.full(episodes, -1)
    held = np.zeros(episodes)
    final_error = np.zeros(episodes)
    final_err_r = np.zeros(episodes)
    final_err_beta = np.zeros(episodes)
    for step in range(1, limit + window + 1):
        # what the environments refuse, a policy's NaN or wrong shape, is refused here too
        actions = batch_actions(policy(obs), (episodes, cfg.n_pursuers, 2), "the policy's actions")
        prey = None if prey_policy is None else prey_policy(sim.prey_observations())
        out = sim.step(actions, prey_actions=prey)
        obs = out.obs
        steps += live
        error_sum += live * out.infos["formation_error"]
        effort_sum += live * (np.clip(actions, -1, 1) ** 2).sum(-1).mean(-1)
        collisions += live * out.infos["collisions"].sum(-1)
        final_error = np.where(live, out.infos["formation_error"], final_error)
        final_err_r = np.where(live, np.abs(out.infos["distance_error"]).mean(-1), final_err_r)
        final_err_beta = np.where(live, np.abs(out.infos["bearing_error"]).mean(-1), final_err_beta)
        newly = live & out.infos["captured"] & (step <= limit)
        capture_step[newly] = step
        in_window = (capture_step >= 0) & (step > capture_step) & (step <= capture_step + window)
        held += in_window & (sim.state.hold_steps > 0)
        live &= ~newly & (step < limit)
        if not live.any() and np.all((capture_step < 0) | (step >= capture_step + window)):
            break
    captured = capture_step >= 0
    return EpisodeScores(
        success=captured.astype(float),
        capture_time=np.where(captured, capture_step * cfg.dt, np.nan),
        hold=np.where(captured, held / window, np.nan),
        formation_error=error_sum / steps,
        final_error=final_error,
        final_err_r=final_err_r,
        final_err_beta=final_err_beta,
        effort=effort_sum / steps,
        collisions=collisions,
        clean_success=(captured & (collisions == 0)).astype(float),
    )


@dataclass
class BatchSummary:
    """Outcome of many seeded episodes of one configuration and policy."""

    episodes: int
    success_rate: float
    capture_time_mean: float | None  # over the captured episodes
    capture_time_median: float | None
    final_err_r: float  # mean over episodes of the mean |e_r| (m) at the episode's end
    final_err_beta: float  # same for |e_beta| (rad)


def run_batch(cfg: HuntingConfig, policy: Policy, episodes: int, seed: int) -> BatchSummary:
    """Play ``episodes`` seeded episodes (seeds ``seed .. seed + episodes - 1``) at once
    (:func:`play`) and summarise them."""
    scores = play(cfg, policy, episodes, seed)
    times = scores.capture_time[np.isfinite(scores.capture_time)]
    return BatchSummary(
        episodes=episodes,
        success_rate=float(scores.success.mean()),
        capture_time_mean=float(times.mean()) if times.size else None,
        capture_time_median=float(np.median(times)) if times.size else None,
        final_err_r=float(scores.final_err_r.mean()),
        final_err_beta=float(scores.final_err_beta.mean()),
    )
