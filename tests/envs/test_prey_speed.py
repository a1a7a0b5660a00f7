"""A prey that controls its speed (``prey_action="turn_and_speed"``): the speed against closed
forms and its bounds, both backends alike, every API and checker, the scripted prey-side
policies fleeing at full speed, and bad input refused by name."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_api_test
from torchrl.envs.utils import check_env_specs

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines.prey_policies import PREY_POLICIES, scripted_prey
from hunting_env.envs.torchrl_env import HuntingTorchRLEnv
from hunting_env.envs.vec_env import PreyVecEnv
from hunting_env.model.dynamics import THETA, V, X, Y
from hunting_env.observe.prey_observation import prey_obs_dim, prey_obs_fields

FAST_CHANGES = {"prey_mode": "agent", "prey_action": "turn_and_speed", "prey_v_max": 24.0}
FAST = HuntingConfig(**FAST_CHANGES)


def _run(cfg, prey_actions, backend="numpy", batch=4, seed=0, team=None):
    """The prey's states ``(T + 1, B, 4)`` under ``prey_actions (T, B, 2)``."""
    sim = BatchedHunting(cfg, num_envs=batch, seed=seed, backend=backend, autoreset=False)
    sim.reset()
    states = [sim.state.bodies[:, -1].copy()]
    for actions in prey_actions:
        moves = np.zeros((batch, cfg.n_pursuers, 2)) if team is None else team
        sim.step(moves, prey_actions=actions)
        states.append(sim.state.bodies[:, -1].copy())
    return np.array(states), sim


def test_the_speed_follows_its_closed_form_within_its_bounds():
    steps, dt, a_max = 30, FAST.dt, FAST.prey_a_max
    accel = np.array([1.0, -1.0, 0.25, 2.0])  # 2.0 is clipped to 1
    actions = np.zeros((steps, 4, 2))
    actions[..., 0] = accel
    prey, _ = _run(FAST.replace(max_cycles=100), actions)
    t = dt * np.arange(steps + 1)[:, None]
    expected = np.clip(FAST.prey_speed + a_max * np.minimum(accel, 1.0) * t, 0.0, 24.0)
    assert np.allclose(prey[..., V], expected, atol=1e-12)
    assert prey[0, :, V].tolist() == [FAST.prey_speed] * 4  # it starts at prey_speed
    assert prey[-1, 1, V] == 0.0 and prey[-1, 0, V] == 24.0  # stopped; at its top speed
    # no turn: a straight line whose length is the integral of the speed (Simpson is exact)
    step = np.hypot(np.diff(prey[..., X], axis=0), np.diff(prey[..., Y], axis=0))
    assert np.allclose(step[0, 2], dt * FAST.prey_speed + 0.5 * a_max * 0.25 * dt**2)
    assert np.allclose(np.diff(prey[..., THETA], axis=0), 0.0)


def test_the_default_prey_action_is_the_turn_only_prey():
    cfg = HuntingConfig(prey_mode="agent")
    assert cfg.prey_action == "turn" and cfg.body_limits[-1].tolist() == [0.0, 1.0, 10.0, 10.0]
    assert cfg.speed_scale == HuntingConfig(prey_mode="agent", prey_v_max=30.0).speed_scale
    assert FAST.speed_scale == cfg.speed_scale - cfg.prey_speed + 24.0
    assert prey_obs_dim(3) == 23 and prey_obs_dim(3, speed=True) == 24
    assert prey_obs_fields(3, world=True, speed=True)[23:] == (
        "OWN_SPEED",
        "WORLD_THREAT",
        "WORLD_THREAT_SIN",
        "WORLD_THREAT_COS",
    )


def test_both_backends_agree_and_the_speed_is_observed():
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1.5, 1.5, (80, 6, 2))
    actions[:40, :3, 0], actions[:40, 3:, 0] = 1.0, -1.0  # to both bounds, then anywhere
    team = rng.uniform(-1, 1, (6, 3, 2))
    runs = {}
    for backend in ("numpy", "numba"):
        prey, sim = _run(FAST, actions, backend=backend, batch=6, team=team)
        runs[backend] = (prey, sim.prey_observations().copy(), sim.observations().copy())
    (prey, prey_obs, obs), (prey_c, prey_obs_c, obs_c) = runs["numpy"], runs["numba"]
    assert np.abs(prey - prey_c).max() < 1e-9
    assert np.abs(prey_obs - prey_obs_c).max() < 1e-6 and np.abs(obs - obs_c).max() < 1e-6
    assert np.allclose(prey_obs[:, 23], prey[-1, :, V] / 24.0, atol=1e-6)
    assert (prey[..., V] >= 0.0).all() and (prey[..., V] <= 24.0).all()
    assert prey[40, :3, V].tolist() == [24.0] * 3 and prey[40, 3:, V].tolist() == [0.0] * 3


def test_a_scripted_prey_policy_flees_at_full_speed():
    base = HuntingConfig(prey_mode="reactive", terminate_on_capture=False, max_cycles=60)
    fast = base.replace(prey_mode="agent", prey_action="turn_and_speed", prey_v_max=20.0)
    policy = PREY_POLICIES["reactive"](fast)
    sim = BatchedHunting(fast, num_envs=3, seed=4)
    sim.reset()
    for _ in range(60):
        action = policy(sim.prey_observations())
        assert action.shape == (3, 2) and (action[:, 0] == 1.0).all()
        sim.step(np.zeros((3, 3, 2)), prey_actions=action)
    assert np.allclose(sim.state.bodies[:, -1, V], 20.0)
    # at its top speed prey_speed, it is the built-in reactive prey
    same = base.replace(prey_mode="agent", prey_action="turn_and_speed")
    scripted = BatchedHunting(base, num_envs=3, seed=4)
    agent = BatchedHunting(same, num_envs=3, seed=4)
    scripted.reset(), agent.reset()
    policy = PREY_POLICIES["reactive"](same)
    for _ in range(60):
        scripted.step(np.zeros((3, 3, 2)))
        agent.step(np.zeros((3, 3, 2)), prey_actions=policy(agent.prey_observations()))
    assert np.abs(scripted.state.bodies - agent.state.bodies).max() < 1e-3


@pytest.mark.parametrize("prey_action, size", [("turn", 1), ("turn_and_speed", 2)])
def test_every_scripted_prey_and_a_pool_of_them_give_the_preys_action(prey_action, size):
    cfg = HuntingConfig(prey_mode="agent", prey_action=prey_action)
    sim = BatchedHunting(cfg, num_envs=8, seed=2)
    sim.reset()
    names = sorted(PREY_POLICIES)
    pool = scripted_prey(",".join(names), cfg)  # self-play's pool of scripted preys
    for policy in [*(PREY_POLICIES[name](cfg) for name in names), pool]:
        action = policy(sim.prey_observations())
        assert action.shape == (8, size) and action.dtype == np.float32
        if size == 2:  # each flees at its top speed
            assert (action[:, 0] == 1.0).all()
    for _ in range(5):
        sim.step(np.zeros((8, 3, 2)), prey_actions=pool(sim.prey_observations()))
    assert (sim.state.bodies[:, -1, V] == cfg.prey_speed).all()


def test_the_parallel_and_aec_envs_pass_pettingzoos_checkers():
    env = hunting_env.parallel_env(**FAST_CHANGES, max_cycles=60)
    assert env.action_space("prey_0").shape == (2,)
    assert env.observation_space("prey_0").shape == (24,)
    parallel_api_test(env, num_cycles=120)
    api_test(hunting_env.env(**FAST_CHANGES, max_cycles=60), num_cycles=120)


def test_the_gymnasium_prey_view_and_the_prey_vec_env_take_two_numbers():
    env = gym.make("hunting_env/HuntingPrey-v1", prey_action="turn_and_speed", max_cycles=40)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.action_space.shape == (2,) and env.observation_space.shape == (24,)
    env.reset(seed=0)
    for _ in range(15):
        env.step(np.array([1.0, 0.0], dtype=np.float32))
    assert env.unwrapped.sim.state.bodies[0, -1, V] == pytest.approx(FAST.prey_speed)  # capped
    vec = PreyVecEnv(FAST, num_episodes=3)
    vec.seed(0)
    assert vec.action_space.shape == (2,)
    vec.reset()
    for _ in range(10):
        obs, *_ = vec.step(np.tile([1.0, 0.2], (3, 1)))
    assert np.allclose(obs[:, 23], (FAST.prey_speed + 10.0) / 24.0, atol=1e-6)
    with pytest.raises(ValueError, match=r"prey actions have shape \(3,\); allowed: \(3, 2\)"):
        vec.step(np.zeros(3))


def test_torchrl_gives_the_prey_group_two_action_values():
    env = HuntingTorchRLEnv(num_envs=4, seed=0, max_cycles=30, **FAST_CHANGES)
    check_env_specs(env)
    rollout = env.rollout(20, break_when_any_done=False)
    assert rollout["prey", "action"].shape == (4, 20, 1, 2)
    assert rollout["prey", "observation"].shape == (4, 20, 1, 24)
    assert torch.isfinite(rollout["next", "prey", "observation"]).all()


def test_bad_prey_speed_input_is_refused_by_name():
    with pytest.raises(ValueError, match="prey_v_max=5.0 is below prey_speed=10.0"):
        HuntingConfig(prey_action="turn_and_speed", prey_v_max=5.0)
    with pytest.raises(ValueError, match="prey_action"):
        HuntingConfig(prey_action="fly")
    sim = BatchedHunting(FAST, num_envs=2, seed=0)
    sim.reset()
    with pytest.raises(ValueError, match=r"allowed: \(2, 2\), one normalised \(acceleration"):
        sim.step(np.zeros((2, 3, 2)), prey_actions=np.zeros(2))
    with pytest.raises(ValueError, match="non-finite"):
        sim.step(np.zeros((2, 3, 2)), prey_actions=[[0.0, 0.0], [np.nan, 0.0]])
    env = hunting_env.parallel_env(**FAST_CHANGES)
    env.reset(seed=0)
    actions = {agent: np.zeros(2) for agent in env.pursuers}
    with pytest.raises(ValueError, match=r"'prey_0' has shape \(1,\); allowed: \(2,\)"):
        env.step({**actions, "prey_0": np.zeros(1)})
    with pytest.raises(ValueError, match="what the prey controls \\(prey_action\\)"):
        BatchedHunting(FAST, num_envs=1).reconfigure(FAST.replace(prey_action="turn"))
