"""Capture is the optimum of reward version 2 and not of version 1: over the return that a
learner discounts, capturing at any step beats staying just outside the tolerances until the
episode is truncated, and capturing sooner beats capturing later, at every discount from 0.9
(BenchMARL's default experiment) to 0.999, for any team size and tolerances, through the numpy
reward and the scalar form the compiled step calls (docs/environments/hunting.md, "Rewards")."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.model import reward
from hunting_env.model.sim import Measurement

DISCOUNTS = (0.9, 0.95, 0.99, 0.995, 0.999)
APPROACH = 60
"""Steps of the approach that every trajectory shares, from the start to just outside the
tolerances."""


def trajectories(cfg: HuntingConfig, start: np.ndarray, captures: np.ndarray):
    """The errors ``(T, K + 1, n, 2)`` (``e_r``, ``e_beta`` at each step after the first) and
    the capture flags ``(T, K + 1)`` of ``K`` trajectories that capture at the steps
    ``captures`` and one, the last, that never does, all sharing the approach from ``start``
    ``(n, 2)`` to 1.05 times the tolerances. A capturing trajectory stays just outside until its
    hold begins, then at half the tolerances for the hold, and ends at its capture; the steps
    after it are padding (masked out of the returns)."""
    tol = np.array([cfg.capture_tol_r, cfg.capture_tol_beta])
    hold, horizon = cfg.capture_hold_steps, cfg.max_cycles
    # just outside in distance, on the bearing: the hovering that pays most (version 1) or
    # costs least (version 2)
    outside = 1.05 * tol * np.sign(start) * np.array([1.0, 0.0])
    steps = np.arange(1, horizon + 1)
    along = np.minimum(steps / APPROACH, 1.0)[:, None, None]
    approach = start + along * (outside - start)  # (T, n, 2)
    rows = len(captures) + 1
    errors = np.repeat(approach[:, None], rows, axis=1)
    completed = np.zeros((horizon, rows), dtype=bool)
    inside = 0.5 * outside
    for row, k in enumerate(captures):
        errors[k - hold : k, row] = inside  # steps k - hold + 1 .. k, 1-based
        completed[k - 1, row] = True
    return errors, completed


def step_rewards(cfg, errors, completed, effort, scalar):
    """The rewards ``(T, K + 1, n)`` of the trajectories, with actions of the given ``effort``
    ``(T, K + 1)`` (each component of every action), through :func:`reward.reward` or
    :func:`reward.reward_one`."""
    horizon, rows, n, _ = errors.shape
    before = np.concatenate([errors[:1], errors[:-1]])  # the first step starts where it ends
    weights = reward.reward_params(cfg)
    out = np.empty((horizon, rows, n))
    for t in range(horizon):
        meas = Measurement(None, errors[t, ..., 0], errors[t, ..., 1])
        previous = reward.slot_distance(Measurement(None, *np.moveaxis(before[t], -1, 0)), cfg)
        if not scalar:
            actions = np.broadcast_to(effort[t][:, None, None], (rows, n, 2))
            out[t] = reward.reward(meas, actions, completed[t], cfg, None, previous)
            continue
        for row in range(rows):
            for i in range(n):
                out[t, row, i], _ = reward.reward_one(
                    errors[t, row, i, 0], errors[t, row, i, 1], effort[t, row], effort[t, row],
                    completed[t, row], False, weights, previous[row, i],
                )  # fmt: skip
    return out


def returns(cfg, start, captures, gamma, scalar=False):
    """For each capture step ``k`` of ``captures``, the discounted returns (mean over the
    pursuers) from the step where the trajectories part, ``k - hold``, on: of capturing at
    ``k``, of never capturing, and of capturing at the next of ``captures`` (``nan`` for the
    last). Before that step the trajectories are the same, so these order the whole returns as
    they do (counted from the start, a late difference is below double precision). Where they
    part, the capturing trajectories act at full effort and the hovering one at none: the
    comparison is tilted against capture."""
    errors, completed = trajectories(cfg, start, captures)
    hold = cfg.capture_hold_steps
    effort = np.zeros(completed.shape)
    for row, k in enumerate(captures):
        effort[k - hold : k, row] = 1.0
    rewards = step_rewards(cfg, errors, completed, effort, scalar).mean(axis=-1)
    for row, k in enumerate(captures):
        rewards[k:, row] = 0.0  # the episode ended at its capture
    later = np.zeros_like(rewards)  # the discounted return from each step on, backwards
    later[-1] = rewards[-1]
    for t in range(len(rewards) - 2, -1, -1):
        later[t] = rewards[t] + gamma * later[t + 1]
    parts = captures - hold
    capture = later[parts, np.arange(len(captures))]
    hover = later[parts, -1]
    next_capture = np.append(later[parts[:-1], np.arange(1, len(captures))], np.nan)
    return capture, hover, next_capture


def capture_steps(cfg: HuntingConfig, count: int | None = None) -> np.ndarray:
    first = APPROACH + cfg.capture_hold_steps
    steps = np.arange(first, cfg.max_cycles + 1)
    if count is not None:
        steps = np.unique(np.linspace(first, cfg.max_cycles, count).astype(int))
    return steps


@settings(max_examples=12, deadline=None)
@given(
    n=st.integers(2, 8),
    tol_r=st.floats(0.2, 3.0),
    tol_beta=st.floats(0.02, 0.4),
    hold=st.sampled_from([0.3, 1.0, 2.0]),
    seed=st.integers(0, 2**16),
)
def test_version_2_pays_capture_more_than_hovering_and_sooner_more_than_later(
    n, tol_r, tol_beta, hold, seed
):
    cfg = HuntingConfig(
        n_pursuers=n, capture_tol_r=tol_r, capture_tol_beta=tol_beta, capture_hold_time=hold
    )
    start = np.random.default_rng(seed).uniform([-40.0, -np.pi], [40.0, np.pi], (n, 2))
    captures = capture_steps(cfg)
    for gamma in DISCOUNTS:
        capture, hover, next_capture = returns(cfg, start, captures, gamma)
        assert (capture > hover).all(), (gamma, captures[capture <= hover][:5])
        assert (capture[:-1] > next_capture[:-1]).all(), gamma  # sooner beats later


@pytest.mark.parametrize("gamma", DISCOUNTS)
def test_the_scalar_form_ranks_the_returns_as_the_numpy_form(gamma):
    cfg = HuntingConfig(n_pursuers=3)
    start = np.array([[30.0, 1.0], [-25.0, -2.0], [12.0, 0.5]])
    captures = capture_steps(cfg, count=6)
    by_numpy = returns(cfg, start, captures, gamma)
    capture, hover, next_capture = returns(cfg, start, captures, gamma, scalar=True)
    assert np.allclose(by_numpy, (capture, hover, next_capture), equal_nan=True)
    assert (capture > hover).all() and (capture[:-1] > next_capture[:-1]).all()


def test_version_1_pays_hovering_more_than_a_late_capture():
    # the reward of Hunting-v0 and -v1: its precision bonus, paid every step beside the slot,
    # outweighs the capture bonus that ends the episode
    cfg = HuntingConfig(n_pursuers=3, reward_version=1)
    start = np.array([[30.0, 1.0], [-25.0, -2.0], [12.0, 0.5]])
    captures = capture_steps(cfg)
    for gamma in (0.999, 1.0):  # undiscounted, or nearly: not capturing is the better policy
        capture, hover, _ = returns(cfg, start, captures, gamma)
        assert capture[0] < hover[0] and (capture < hover).mean() > 0.3, gamma
    capture, hover, _ = returns(cfg, start, captures, 0.9)
    assert (capture > hover).all()  # at short horizons capture still wins


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_version_2_steps_pay_about_one_and_episodes_tens_where_version_1_pays_thousands(backend):
    # random actions from random starts, the default task, until truncation
    for version in (1, 2):
        cfg = HuntingConfig(prey_mode="reactive", reward_version=version)
        sim = BatchedHunting(cfg, num_envs=16, seed=0, backend=backend)
        sim.reset()
        rng = np.random.default_rng(0)
        total = np.zeros((16, cfg.n_pursuers))
        for _ in range(cfg.max_cycles):
            out = sim.step(rng.uniform(-1, 1, (16, cfg.n_pursuers, 2)))
            total += out.rewards
            if version == 2:  # shaping at most (v_max + v_p) dt / r0 times its weight: 1.5
                assert np.abs(out.rewards).max() <= 1.5
        if version == 2:
            assert np.abs(total).max() < 100.0
        else:
            assert total.mean() < -1000.0
