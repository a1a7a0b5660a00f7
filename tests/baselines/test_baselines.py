"""The Lyapunov laws: the paper's case A, the linear closed loop, the cooperative sum."""

import numpy as np
import pytest

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines import (
    POLICIES,
    CooperativeLyapunovPolicy,
    DictPolicy,
    FeedforwardLyapunovPolicy,
    IndividualLyapunovPolicy,
    LyapunovGains,
    LyapunovPolicy,
    PurePursuitPolicy,
    RandomPolicy,
)
from hunting_env.baselines.lyapunov import TRACKING_GAINS
from hunting_env.observe.observation import (
    ERR_R,
    INV_TEAM_SIZE,
    SPEED,
    fit_policy,
    obs_dim,
    observed_by,
)


def run_episode(cfg, policy, seed=0):
    env = hunting_env.parallel_env(config=cfg)
    act = DictPolicy(policy)
    obs, info = env.reset(seed=seed)
    while env.agents:
        obs, _, _, _, info = env.step(act(obs))
    return info["pursuer_0"]


@pytest.mark.slow
@pytest.mark.parametrize("dt", [0.1, 0.02])
def test_paper_case_a_is_captured_within_30_seconds(dt):
    cfg = HuntingConfig.paper_case_a(dt=dt, max_cycles=round(30 / dt))
    info = run_episode(cfg, CooperativeLyapunovPolicy(cfg))
    assert info["captured"] and info["time"] <= 30.0


def test_pure_pursuit_and_random_do_not_capture_case_a():
    cfg = HuntingConfig.paper_case_a(max_cycles=300)
    assert not run_episode(cfg, PurePursuitPolicy(cfg))["captured"]
    assert not run_episode(cfg, RandomPolicy(seed=0))["captured"]


def _near_slot_start(n=3, err_r=(2.0, -1.5, 1.0), err_beta=(0.1, -0.08, 0.05), heading=0.4):
    """Pursuers close to their slots, moving with the prey: no limit saturates."""
    slots = 2 * np.pi * np.arange(n) / n
    pursuers = []
    for phi, dr, db in zip(slots, err_r, err_beta):
        r, beta = 10.0 + dr, phi + db
        pursuers.append((-r * np.cos(beta), -r * np.sin(beta), heading, 10.0))
    return HuntingConfig(
        start="fixed",
        initial_pursuers=tuple(pursuers),
        initial_prey=(0.0, 0.0, heading),
        prey_mode="straight",
        slot_assignment="fixed",
        dt=0.01,
        max_cycles=600,
        capture_tol_r=1e-6,
        capture_tol_beta=1e-6,
    )


def _closed_form(l1, l2, e0, de0, times):
    """Solution of e'' = -l1 e - l2 e' for each column."""
    system = np.array([[0.0, 1.0], [-l1, -l2]])
    values, vectors = np.linalg.eig(system)
    coeffs = np.linalg.solve(vectors, np.array([e0, de0]))
    return np.real(vectors[0] @ (coeffs[:, None] * np.exp(np.outer(values, times))))


def _simulate(cfg, policy, steps, prey_turn=None):
    """Errors, rates and whether any action saturated; ``prey_turn``: an agent prey's
    constant normalised turn rate."""
    sim = BatchedHunting(cfg, num_envs=1, seed=0)
    obs = sim.reset()
    prey_actions = None if prey_turn is None else np.full((1, 1), prey_turn)
    errors, rates, saturated = [], [], False
    for _ in range(steps):
        m = sim.measurement
        errors.append(np.stack([m.err_r[0], m.err_beta[0]]))
        rates.append(np.stack([m.rel.r_dot[0], m.rel.beta_dot[0]]))
        actions = policy(obs[0])
        saturated |= bool((np.abs(actions) >= 1.0).any())
        obs = sim.step(actions[None], prey_actions=prey_actions).obs
    return np.array(errors), np.array(rates), saturated


def test_individual_law_follows_the_linear_closed_loop():
    cfg = _near_slot_start()
    policy = IndividualLyapunovPolicy(cfg)
    errors, rates, saturated = _simulate(cfg, policy, 500)
    assert not saturated
    times = np.arange(500) * cfg.dt
    for k, (l1, l2) in enumerate(zip(policy.gains.lambda1, policy.gains.lambda2)):
        for i in range(3):
            predicted = _closed_form(l1, l2, errors[0, k, i], rates[0, k, i], times)
            scale = np.abs(errors[:, k, i]).max()
            assert np.abs(errors[:, k, i] - predicted).max() < 0.02 * scale
    # and the errors do decay
    assert np.abs(errors[-1]).max() < 0.7 * np.abs(errors[0]).max()


def _closed_loop_miss(policy, errors, rates, dt):
    """The largest departure of each error from ``e'' = -l1 e - l2 e'``, as a share of its
    largest value, from the second step on (the prey's turn is observed a step late)."""
    times = np.arange(len(errors) - 1) * dt
    misses = []
    for k, (l1, l2) in enumerate(zip(policy.gains.lambda1, policy.gains.lambda2)):
        for i in range(errors.shape[2]):
            predicted = _closed_form(l1, l2, errors[1, k, i], rates[1, k, i], times)
            scale = np.abs(errors[1:, k, i]).max()
            misses.append(np.abs(errors[1:, k, i] - predicted).max() / scale)
    return max(misses)


def test_feedforward_law_keeps_the_linear_closed_loop_against_a_turning_prey():
    """With the prey's turn fed forward the errors follow e'' = -l1 e - l2 e'; the same gains
    without it (eq. 23 as printed) do not."""
    cfg = _near_slot_start().replace(prey_mode="agent", obs_version=1)
    feedforward = FeedforwardLyapunovPolicy(cfg)
    paper_form = CooperativeLyapunovPolicy(cfg, gains=TRACKING_GAINS)
    errors, rates, saturated = _simulate(cfg, feedforward, 300, prey_turn=0.3)
    assert not saturated
    miss = _closed_loop_miss(feedforward, errors, rates, cfg.dt)
    assert miss < 0.03
    errors, rates, _ = _simulate(cfg, paper_form, 300, prey_turn=0.3)
    assert _closed_loop_miss(paper_form, errors, rates, cfg.dt) > 5 * miss


def test_feedforward_law_reads_observation_version_1_on_every_task():
    cfg = HuntingConfig()
    policy = POLICIES["cooperative_feedforward"](cfg)
    task, fitted = fit_policy(policy, cfg)
    assert task.obs_version == 1 and fitted is policy
    obs = hunting_env.parallel_env(config=task).reset(seed=0)[0]
    assert np.stack(list(obs.values())).shape == (3, obs_dim(task))
    with pytest.raises(ValueError, match=r"observation version 1.*PREY_TURN_RATE.*obs_version=1"):
        policy(np.zeros((3, 12)))


def test_cooperative_sum_obeys_its_own_closed_loop():
    """S = sum_i e_i1 obeys S'' = -(l1 + n l3) S - l2 S' under eq. 23, not the individual loop."""
    cfg = _near_slot_start(err_r=(2.0, 1.5, 1.0), err_beta=(0.1, 0.08, 0.05))
    gains = LyapunovGains(lambda3=(0.05, 0.05))
    errors, rates, saturated = _simulate(cfg, LyapunovPolicy(cfg, gains=gains), 500)
    assert not saturated
    times = np.arange(500) * cfg.dt
    n = cfg.n_pursuers
    for k in range(2):
        total, total_rate = errors[:, k].sum(axis=1), rates[:, k].sum(axis=1)
        l1, l2, l3 = gains.lambda1[k], gains.lambda2[k], gains.lambda3[k]
        cooperative = _closed_form(l1 + n * l3, l2, total[0], total_rate[0], times)
        individual = _closed_form(l1, l2, total[0], total_rate[0], times)
        miss_cooperative = np.abs(total - cooperative).max()
        miss_individual = np.abs(total - individual).max()
        assert miss_cooperative < 0.02 * np.abs(total).max()
        assert miss_cooperative < 0.2 * miss_individual


def test_consensus_form_is_a_different_law():
    cfg = HuntingConfig()
    obs = hunting_env.parallel_env(config=cfg).reset(seed=0)[0]
    batch = np.stack(list(obs.values()))
    summed = LyapunovPolicy(cfg, coupling="sum").controls(batch)
    consensus = LyapunovPolicy(cfg, coupling="consensus").controls(batch)
    assert np.isfinite(consensus).all() and not np.allclose(summed, consensus)


@pytest.mark.parametrize("name", sorted(POLICIES))
def test_policies_never_return_nan(name):
    policy = POLICIES[name](HuntingConfig(n_pursuers=4))
    cfg = observed_by(policy, HuntingConfig(n_pursuers=4))
    env = hunting_env.parallel_env(config=cfg)
    low, high = env.observation_space("pursuer_0").low, env.observation_space("pursuer_0").high
    rng = np.random.default_rng(0)
    obs = rng.uniform(low, high, (5000, obs_dim(cfg))).astype(np.float32)
    obs[:1000, SPEED] = 0.0  # v = 0: B is singular
    obs[1000:2000, ERR_R] = -1.0  # r = 0: on top of the prey
    obs[2000:2100] = low
    obs[2100:2200] = high
    obs[:, INV_TEAM_SIZE] = 0.25
    actions = policy(obs)
    assert actions.shape == (5000, 2) and actions.dtype == np.float32
    assert np.isfinite(actions).all() and (np.abs(actions) <= 1.0).all()


def test_policies_refuse_bad_observations():
    policy = CooperativeLyapunovPolicy(HuntingConfig())
    with pytest.raises(ValueError, match=r"shape \(3, 5\); allowed: \(\.\.\., 12\)"):
        policy(np.zeros((3, 5)))
    with pytest.raises(ValueError, match="NaN"):
        policy(np.full((2, 12), np.nan))
    with pytest.raises(ValueError, match="lambda1"):
        LyapunovGains(lambda1=(0.1, -1.0))
    with pytest.raises(ValueError, match="coupling"):
        LyapunovPolicy(HuntingConfig(), coupling="mean")


def test_dict_policy_keeps_agent_names():
    cfg = HuntingConfig()
    env = hunting_env.parallel_env(config=cfg)
    obs, _ = env.reset(seed=0)
    actions = DictPolicy(CooperativeLyapunovPolicy(cfg))(obs)
    assert list(actions) == env.agents
    batch = CooperativeLyapunovPolicy(cfg)(np.stack([obs[a] for a in env.agents]))
    assert np.array_equal(actions["pursuer_2"], batch[2])
