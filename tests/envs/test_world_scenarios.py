"""The real world's named scenarios: the ecosystem's checkers, determinism, the safe law,
rendering and the evaluation suite."""

import os

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test, parallel_seed_test

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines import POLICIES, SafeCooperativePolicy
from hunting_env.config.scenarios import WORLD_SCENARIOS
from hunting_env.observe.observation import OBS_FIELDS, fit_policy, obs_fields
from hunting_env.paper.episodes import play
from hunting_env.training.evaluate import SUITES, WORLD_SUITE, evaluate

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
NAMES = sorted(WORLD_SCENARIOS)


def test_the_world_suite_names_the_six_scenarios():
    assert set(WORLD_SUITE) == set(NAMES) == {
        "obstacles", "arena", "noisy_sensing", "delayed", "ring_comm", "mixed_team"
    }  # fmt: skip
    assert set(SUITES["all"]) == set(SUITES["default"]) | set(WORLD_SUITE)


@pytest.mark.parametrize("name", NAMES)
def test_every_scenario_passes_pettingzoos_checkers(name):
    parallel_api_test(hunting_env.parallel_env(scenario=name), num_cycles=200)
    parallel_seed_test(lambda: hunting_env.parallel_env(scenario=name))


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("view", ["HuntingCentralized-v1", "HuntingSinglePursuer-v0"])
def test_every_scenario_passes_gymnasiums_checker(name, view):
    env = gym.make(f"hunting_env/{view}", scenario=name, render_mode="rgb_array")
    check_env(env.unwrapped, skip_render_check=False)


@pytest.mark.parametrize("name", NAMES)
def test_the_same_seed_gives_the_same_episode_bit_for_bit(name):
    def episode():
        env = hunting_env.parallel_env(scenario=name)
        law = POLICIES["safe_cooperative"](env.config)
        obs, _ = env.reset(seed=123)
        rows = []
        for _ in range(80):
            team = np.stack([obs[a] for a in env.possible_agents])
            obs, rewards, *_, infos = env.step(dict(zip(env.possible_agents, law(team))))
            rows.append((team, [rewards[a] for a in env.possible_agents], infos))
            if not env.agents:
                break
        return rows

    first, second = episode(), episode()
    for (obs_a, rew_a, info_a), (obs_b, rew_b, info_b) in zip(first, second):
        assert np.array_equal(obs_a, obs_b) and rew_a == rew_b and info_a == info_b


def test_the_safe_law_avoids_what_the_cooperative_law_hits():
    cfg = HuntingConfig.from_scenario("obstacles")
    plain = play(cfg, POLICIES["cooperative"](cfg), 60, seed=7)
    safe = play(cfg, SafeCooperativePolicy(cfg), 60, seed=7)
    assert plain.collisions.mean() > 2.0
    assert safe.collisions.mean() < plain.collisions.mean() / 2
    assert safe.success.mean() > 0.5  # and it still hunts


def test_the_safe_law_is_the_cooperative_law_where_it_sees_nothing():
    cfg = HuntingConfig(n_pursuers=4)  # no world fields
    obs = BatchedHunting(cfg, num_envs=8, seed=0).reset()
    assert np.array_equal(SafeCooperativePolicy(cfg)(obs), POLICIES["cooperative"](cfg)(obs))
    # with obstacles beyond the sensing range the layer changes nothing either
    far = HuntingConfig.from_scenario("obstacles", obstacle_sensing_range=1e-3)
    obs = BatchedHunting(far, num_envs=8, seed=0).reset()
    assert np.array_equal(SafeCooperativePolicy(far)(obs), POLICIES["cooperative"](far)(obs))


def test_rendering_draws_the_obstacles_and_the_walls():
    env = hunting_env.parallel_env(
        scenario="obstacles",
        arena_half_width=28.0,
        start_distance_min=15.0,
        start_distance_max=26.0,
        render_mode="rgb_array",
    )
    env.reset(seed=3)
    env.sim.state.bodies[0, -1, 0] = 15.0  # the camera follows the prey: the wall x = 28 in view
    with_world = env.render()
    env.sim.state = env.sim.state._replace(obstacles=env.sim.state.obstacles[:, :0])
    without = env.render()
    grey = (np.abs(with_world.astype(int) - [110, 110, 120]).sum(-1) < 6).sum()
    assert grey > 200 and (np.abs(without.astype(int) - [110, 110, 120]).sum(-1) < 6).sum() == 0
    walls = (np.abs(with_world.astype(int) - [60, 60, 60]).sum(-1) < 6).sum()
    assert walls > 100


class Blind:
    """A stand-in for a learned policy trained on version 0's 12 fields."""

    obs_size = 12
    obs_version = 0
    observation_fields = OBS_FIELDS

    def __call__(self, obs):
        assert obs.shape[-1] == 12
        return POLICIES["cooperative"](HuntingConfig())(obs)


def test_a_learned_policy_plays_the_world_blind():
    cfg = HuntingConfig.from_scenario("obstacles")
    assert fit_policy(POLICIES["cooperative"], cfg) == (cfg, POLICIES["cooperative"])
    rows = evaluate({"blind": [lambda cfg: Blind()]}, ["obstacles", "mixed_team"], episodes=4)
    assert [r["scenario"] for r in rows] == ["obstacles", "mixed_team"]
    assert all(r["collisions_low"] <= r["collisions"] <= r["collisions_high"] for r in rows)


@pytest.mark.parametrize("name", NAMES)
def test_every_scenario_passes_torchrls_spec_check(name):
    from torchrl.envs.utils import check_env_specs

    from hunting_env.envs.torchrl_env import HuntingTorchRLEnv

    env = HuntingTorchRLEnv(HuntingConfig.from_scenario(name), num_envs=3, seed=0)
    check_env_specs(env)
    assert env.observation_spec["state"].shape[-1] == env.cores[0].global_state().shape[-1]


def test_the_contacts_split_into_obstacles_walls_and_pursuers():
    from hunting_env.paper.contacts import contact_split

    cfg = HuntingConfig.from_scenario("obstacles", arena_half_width=70.0, max_cycles=200)
    plain = contact_split(cfg, POLICIES["cooperative"](cfg), 20, seed=5)
    safe = contact_split(cfg, SafeCooperativePolicy(cfg), 20, seed=5)
    assert plain["obstacle"] > 0 and safe["obstacle"] < plain["obstacle"] / 2
    # the parts add up to what infos["collisions"] counted
    sim = BatchedHunting(cfg.replace(terminate_on_capture=False), num_envs=20, seed=5)
    obs, total, law = sim.reset(), 0, POLICIES["cooperative"](cfg)
    for _ in range(200):
        out = sim.step(np.asarray(law(obs), dtype=np.float64))
        obs, total = out.obs, total + out.infos["collisions"].sum()
    assert np.isclose(sum(plain.values()), total / 20)


def test_evaluate_sets_a_field_in_every_scenario(tmp_path):
    from hunting_env.config.command_line import config_changes
    from hunting_env.training.evaluate import main

    assert config_changes(["sensing_delay=2", "v_max=[20, 15, 15]"]) == {
        "sensing_delay": 2, "v_max": [20, 15, 15]
    }  # fmt: skip
    with pytest.raises(ValueError, match="FIELD=VALUE"):
        config_changes(["sensing_delay"])
    args = ["--scenario", "reactive", "--policy", "cooperative", "--episodes", "3"]
    assert main([*args, "--set", "sensing_delay=2", "--out", str(tmp_path / "a")]) == 0
    assert main([*args, "--out", str(tmp_path / "b")]) == 0
    delayed = (tmp_path / "a" / "results.md").read_text()
    assert delayed.startswith("Every scenario with {'sensing_delay': 2}.")
    assert delayed != (tmp_path / "b" / "results.md").read_text()
    assert main([*args, "--set", "sensing_delay=-1", "--out", str(tmp_path / "c")]) == 2


class Remembering:
    """A stand-in for a learned policy trained with its last three actions observed."""

    observation_settings = {"obs_version": 1, "obs_last_actions": 3}
    observation_fields = obs_fields(HuntingConfig(obs_version=1, obs_last_actions=3))
    obs_size = 25

    def __init__(self):
        self.previous = None
        self.remembered = []

    def __call__(self, obs):
        assert obs.shape[-1] == 25
        self.remembered.append((self.previous, obs[..., 19:21].copy()))
        actions = POLICIES["cooperative"](HuntingConfig(obs_version=1))(obs[..., :19])
        self.previous = np.clip(actions, -1, 1)
        return actions


@pytest.mark.parametrize("name", ["obstacles", "arena", "mixed_team"])
def test_a_run_with_remembered_actions_reads_them_by_name_in_the_world(name):
    """The world's fields come before the remembered actions in the task's observation: the
    run must still be given its own last actions, not obstacle, wall or limit fields."""
    policy = Remembering()
    cfg, fitted = fit_policy(policy, HuntingConfig.from_scenario(name, max_cycles=20))
    assert obs_fields(cfg)[19] != "LAST_ACTION_0_ACCEL"  # the world's fields sit there
    play(cfg, fitted, 4, seed=3)
    for previous, seen in policy.remembered[1:]:
        np.testing.assert_allclose(seen, previous, atol=1e-6)


def test_a_run_that_reads_a_field_the_task_lacks_is_refused_by_name():
    class WorldRun(Blind):
        observation_fields = obs_fields(HuntingConfig.from_scenario("obstacles"))

    with pytest.raises(ValueError, match="OBSTACLE_0_DISTANCE"):
        fit_policy(WorldRun(), HuntingConfig())


def test_a_learned_policy_plays_with_the_observation_it_was_trained_on():
    from hunting_env.observe.observation import observed_by

    cfg = HuntingConfig.from_scenario("delayed")
    assert observed_by(Remembering(), cfg).obs_last_actions == 3
    assert observed_by(POLICIES["cooperative"](cfg), cfg) is cfg
    rows = evaluate({"remembering": [lambda cfg: Remembering()]}, ["delayed"], episodes=3)
    assert rows[0]["episodes"] == 3


@pytest.mark.parametrize("name", ["obstacles", "mixed_team"])
def test_every_scripted_policy_plays_the_worlds_observation(name):
    cfg = HuntingConfig.from_scenario(name)
    for policy in POLICIES:
        # as every rollout plays it: the task built with the observation it reads
        task, fitted = fit_policy(POLICIES[policy](cfg), cfg)
        obs = BatchedHunting(task, num_envs=4, seed=0).reset()
        actions = fitted(obs)
        assert actions.shape == obs.shape[:-1] + (2,) and np.isfinite(actions).all()


def test_whether_the_world_is_observed_agrees_with_its_fields():
    from hunting_env.config.scenarios import SCENARIOS
    from hunting_env.observe.world_observation import has_world_fields, world_fields

    for name in SCENARIOS:
        cfg = HuntingConfig.from_scenario(name)
        assert has_world_fields(cfg) == bool(world_fields(cfg)), name
