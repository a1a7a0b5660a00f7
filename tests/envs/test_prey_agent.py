"""The prey as an agent (``prey_mode="agent"``): its observation against closed forms, its
zero-sum reward, both backends alike, and the scripted prey acting through it reproduce the
built-in behaviours."""

import numpy as np
import pytest

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines import CooperativeLyapunovPolicy
from hunting_env.baselines.prey_policies import (
    PREY_POLICIES,
    RandomTurnPrey,
    RandomTurns,
    ReactivePrey,
    StraightPrey,
)
from hunting_env.model.sim import measure
from hunting_env.observe.prey_observation import (
    BEARING_COS,
    BEARING_SIN,
    DISTANCE,
    HEADING_COS,
    HEADING_SIN,
    INV_TEAM_SIZE,
    RANGE_RATE,
    SPEED,
    TURN_RATE,
    observe_prey,
    prey_obs_dim,
    prey_obs_fields,
    pursuer_blocks,
)

AGENT = HuntingConfig(prey_mode="agent", n_pursuers=4)


def _random_episode_states(backend="numpy", steps=40, batch=6, seed=0):
    sim = BatchedHunting(AGENT, num_envs=batch, seed=seed, backend=backend)
    sim.reset()
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        sim.step(rng.uniform(-1, 1, (batch, 4, 2)), prey_actions=rng.uniform(-1.5, 1.5, batch))
    return sim


def test_prey_observation_equals_its_closed_forms():
    sim = _random_episode_states()
    obs, bodies, cfg = sim.prey_observations(), sim.state.bodies, AGENT
    assert obs.shape == (6, prey_obs_dim(4)) == (6, len(prey_obs_fields(4)))
    low, high = sim.prey_observation_bounds()
    assert ((obs >= low) & (obs <= high)).all()
    scale = max(abs(cfg.v_min), cfg.v_max) + cfg.prey_speed
    for b in range(6):
        xp, yp, thp, vp = bodies[b, -1]
        d = bodies[b, :-1, :2] - [xp, yp]  # from the prey to each pursuer
        r = np.hypot(d[:, 0], d[:, 1])
        order = np.argsort(r)
        assert np.all(np.diff(r[order]) > 0)  # no ties in a random state
        velocity = bodies[b, :-1, 3, None] * np.stack(
            [np.cos(bodies[b, :-1, 2]), np.sin(bodies[b, :-1, 2])], -1
        )
        relative_velocity = velocity - vp * np.array([np.cos(thp), np.sin(thp)])
        r_dot = (d * relative_velocity).sum(-1) / r
        bearing = np.arctan2(d[:, 1], d[:, 0]) - thp
        heading = bodies[b, :-1, 2] - thp
        block = pursuer_blocks(obs[b])
        expected = {
            DISTANCE: r / (r + cfg.r0),
            BEARING_SIN: np.sin(bearing),
            BEARING_COS: np.cos(bearing),
            RANGE_RATE: r_dot / scale,
            HEADING_SIN: np.sin(heading),
            HEADING_COS: np.cos(heading),
            SPEED: (bodies[b, :-1, 3] - vp) / scale,
        }
        for field, values in expected.items():
            assert np.allclose(block[:, field], values[order], atol=2e-6), field
        assert obs[b, TURN_RATE] == pytest.approx(sim.state.controls[b, -1, 1] / cfg.prey_omega_max)
        assert obs[b, INV_TEAM_SIZE] == pytest.approx(0.25)


def test_prey_observation_does_not_depend_on_how_pursuers_are_numbered():
    sim = _random_episode_states()
    state = sim.state
    permutation = [2, 0, 3, 1]
    bodies = state.bodies[:, [*permutation, 4]]
    controls = state.controls[:, -1, 1]
    relabelled = measure(state._replace(bodies=bodies, slots=state.slots[:, permutation]), AGENT)
    again = observe_prey(bodies, controls, relabelled.rel, AGENT)
    assert np.array_equal(again, sim.prey_observations())


def test_both_backends_step_an_agent_prey_alike():
    rng = np.random.default_rng(1)
    sims = [
        BatchedHunting(AGENT, num_envs=8, seed=3, backend=b, autoreset=True)
        for b in ("numpy", "numba")
    ]
    for sim in sims:
        sim.reset()
    for _ in range(120):
        actions, prey_actions = rng.uniform(-1, 1, (8, 4, 2)), rng.uniform(-1, 1, (8, 1))
        a, b = (sim.step(actions, prey_actions=prey_actions) for sim in sims)
        assert np.allclose(a.prey_obs, b.prey_obs, atol=1e-5)
        assert np.allclose(a.prey_rewards, b.prey_rewards, atol=1e-8)
        assert np.array_equal(a.terminated | a.truncated, b.terminated | b.truncated)
        assert np.allclose(sims[0].state.bodies, sims[1].state.bodies, atol=1e-9)
    assert np.allclose(sims[0].state.controls[:, -1, 1], np.clip(prey_actions[:, 0], -1, 1))


@pytest.mark.parametrize("version", [1, 2])
def test_the_prey_is_paid_the_negative_of_the_team_mean_capture_bonus_included(version):
    cfg = HuntingConfig(prey_mode="agent", prey_speed=5.0, reward_version=version)
    paid = cfg.capture_bonus if version == 1 else cfg.capture_reward
    sim = BatchedHunting(cfg, num_envs=4, seed=0, autoreset=True)
    obs = sim.reset()
    law = CooperativeLyapunovPolicy(cfg)
    captured = 0
    for _ in range(200):
        out = sim.step(law(obs), prey_actions=np.zeros(4))
        obs = out.obs
        assert np.array_equal(out.prey_rewards, -out.rewards.mean(axis=1))
        captured += int(out.terminated.sum())
        if out.terminated.any():
            assert out.prey_rewards[out.terminated].max() < -paid + 0.1 * paid
    assert captured > 0  # the bonus was part of it


def test_parallel_env_pays_and_informs_the_prey():
    env = hunting_env.parallel_env(prey_mode="agent")
    env.reset(seed=2)
    actions = {a: env.action_space(a).sample() for a in env.agents}
    _, rewards, terminations, _, infos = env.step(actions)
    team = [rewards[a] for a in env.pursuers]
    assert rewards["prey_0"] == pytest.approx(-np.mean(team), abs=1e-12)
    assert set(terminations) == {*env.pursuers, "prey_0"}
    assert infos["prey_0"]["time"] == infos["pursuer_0"]["time"] == pytest.approx(0.1)


def _trajectories(cfg, prey_policy=None, steps=300, start=None):
    """The bodies of 4 seeded episodes under the cooperative law, with the prey steered by
    ``prey_policy`` through its observation (``prey_mode="agent"``) or by the simulator."""
    sim = BatchedHunting(cfg, num_envs=4, seed=11, backend="numpy")
    obs = sim.reset()
    if start is not None:
        start(sim)
    law = CooperativeLyapunovPolicy(cfg)
    path = [sim.state.bodies.copy()]
    for _ in range(steps):
        prey = None if prey_policy is None else prey_policy(sim.prey_observations())
        obs = sim.step(law(obs), prey_actions=prey).obs
        path.append(sim.state.bodies.copy())
    return np.array(path)


def test_an_agent_prey_that_does_not_turn_is_the_straight_prey_bit_for_bit():
    base = HuntingConfig(prey_mode="straight", terminate_on_capture=False)
    scripted = _trajectories(base)
    agent = _trajectories(base.replace(prey_mode="agent"), StraightPrey(base))
    assert np.array_equal(scripted, agent)


@pytest.mark.parametrize("mode", ["reactive", "random", "reactive_noisy"])
def test_scripted_prey_policies_reproduce_the_built_in_modes(mode):
    base = HuntingConfig(prey_mode=mode, terminate_on_capture=False, prey_turn_switch_rate=0.5)
    policy = PREY_POLICIES[mode](base)
    turns = getattr(policy, "random_turns", None)

    def the_episodes_own_turns(sim):  # the built-in mode's keys and initial turn
        turns.start(sim.state.noise_key, sim.state.prey_random_turn)

    scripted = _trajectories(base)
    start = None if turns is None else the_episodes_own_turns
    agent = _trajectories(base.replace(prey_mode="agent"), policy, start=start)
    assert np.abs(scripted - agent).max() < 1e-3
    moved = np.abs(np.diff(scripted[:, :, -1, 2], axis=0)).sum()
    assert moved > 1.0  # the prey did turn, so agreement says something


def test_scripted_prey_policies_refuse_wrong_observations():
    cfg = HuntingConfig(prey_mode="agent")
    for policy in (StraightPrey(cfg), ReactivePrey(cfg), RandomTurnPrey(cfg, RandomTurns(cfg))):
        with pytest.raises(ValueError, match=r"allowed: \(B, 23\)"):
            policy(np.zeros((2, 12)))
        with pytest.raises(ValueError, match="non-finite"):
            policy(np.full((2, 23), np.nan))
