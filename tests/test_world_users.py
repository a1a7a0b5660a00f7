"""What outside users hit in the newer surfaces (the world, sensing, the prey, TorchRL,
self-play): learned teams in the world, by name; sensing switched on mid-run; clean capture."""

import gymnasium as gym
import numpy as np
import pytest

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.observation import obs_fields
from hunting_env.training import SHIPPED_POLICY, SHIPPED_PREY

pytest.importorskip("stable_baselines3")


def test_a_learned_team_renders_a_world_scenario(tmp_path):
    from hunting_env.cli import main

    out = tmp_path / "team.gif"
    args = ["render", "--checkpoint", str(SHIPPED_POLICY), "--scenario", "obstacles"]
    assert main([*args, "--out", str(out), "--every", "50", "--size", "64"]) == 0
    assert out.stat().st_size > 0


def test_a_learned_team_crossplays_a_world_scenario(tmp_path):
    from hunting_env.training.evaluate import main

    args = ["--crossplay", "--scenario", "obstacles", "--learned", f"ppo={SHIPPED_POLICY}"]
    assert main([*args, "--prey", "reactive", "--episodes", "2", "--out", str(tmp_path)]) == 0
    assert "ppo" in (tmp_path / "crossplay.md").read_text()


def test_a_prey_trains_against_a_learned_team_in_the_world():
    from hunting_env.prey_vec_env import PreyVecEnv

    venv = PreyVecEnv(scenario="obstacles", num_episodes=3, pursuers=str(SHIPPED_POLICY))
    assert venv.configs[0].obs_version == 1 and venv.configs[0].obs_obstacles > 0
    obs = venv.reset()
    for _ in range(3):
        venv.step_async(np.zeros((3, 1), dtype=np.float32))
        obs, rewards, _, _ = venv.step_wait()
    assert obs.shape[0] == 3 and np.isfinite(rewards).all()


def test_the_gym_prey_view_plays_a_version_1_team():
    env = gym.make("hunting_env/HuntingPrey-v0", pursuers=str(SHIPPED_POLICY)).unwrapped
    assert env.config.obs_version == 1
    obs, _ = env.reset(seed=0)
    obs, reward, *_ = env.step(np.zeros(1, dtype=np.float32))
    assert env.observation_space.contains(obs) and np.isfinite(reward)


def test_a_prey_run_is_not_a_pursuer_team():
    from hunting_env.prey_vec_env import PreyVecEnv

    with pytest.raises(ValueError, match="trained the prey, not a pursuer team"):
        PreyVecEnv(num_episodes=1, pursuers=str(SHIPPED_PREY))


def test_the_shipped_team_is_fed_its_fields_by_name_in_the_world():
    from hunting_env.observation import FieldSelection, fit_policy
    from hunting_env.training.policy import load_run

    team = load_run(SHIPPED_POLICY)
    assert team.observation_fields == obs_fields(HuntingConfig(obs_version=1))
    cfg, fitted = fit_policy(team, HuntingConfig.from_scenario("arena"))
    assert isinstance(fitted, FieldSelection)
    names = obs_fields(cfg)
    assert [names[c] for c in fitted.columns] == list(team.observation_fields)


def test_turning_sensing_on_mid_run_keeps_the_last_observation():
    sim = BatchedHunting(HuntingConfig(), 4, seed=0)
    sim.reset()
    out = sim.step(np.zeros((4, 3, 2)))
    before = out.obs.copy()
    sim.reconfigure(HuntingConfig(sensing_dropout=0.9))
    rows = []
    for _ in range(5):
        out = sim.step(np.zeros((4, 3, 2)))
        rows.append(out.obs)
    rows = np.concatenate(rows)
    assert not (np.abs(rows).sum(-1) == 0).any()  # no measurement reads as all zeros
    # what a lost measurement holds is what was observed before the switch
    assert np.isin(before, rows).any()


def test_turning_sensing_on_through_set_attr_keeps_the_observations():
    from hunting_env.vec_env import HuntingVecEnv

    venv = HuntingVecEnv(num_episodes=4)
    venv.seed(0)
    venv.reset()
    venv.set_attr("sensing_dropout", 0.9)
    for _ in range(5):
        venv.step_async(np.zeros((12, 2), dtype=np.float32))
        obs, *_ = venv.step_wait()
        assert not (np.abs(obs).sum(-1) == 0).any()


def test_clean_capture_counts_only_captures_without_contact():
    from hunting_env.baselines import POLICIES
    from hunting_env.baselines.episodes import play

    cfg = HuntingConfig.from_scenario("obstacles", obstacle_count=24, max_cycles=300)
    scores = play(cfg, POLICIES["cooperative"](cfg), 12, seed=1)
    clean = scores.success.astype(bool) & (scores.collisions == 0)
    np.testing.assert_array_equal(scores.clean_success, clean)
    assert scores.clean_success.sum() < scores.success.sum()  # contacts happen here


def test_clean_capture_is_in_every_table(tmp_path):
    import json

    from hunting_env.training.evaluate import main

    args = ["--scenario", "obstacles", "--policy", "cooperative", "--episodes", "3"]
    assert main([*args, "--out", str(tmp_path)]) == 0
    row = json.loads((tmp_path / "results.json").read_text())["rows"][0]
    assert {"clean_success", "clean_success_low", "clean_success_high"} <= set(row)
    assert row["clean_success"] <= row["success"]
    assert "clean capture" in (tmp_path / "results.md").read_text()


def test_a_parallel_env_still_plays_the_shipped_team_on_the_open_plane():
    env = hunting_env.parallel_env(obs_version=1)
    from hunting_env.baselines.adapter import DictPolicy
    from hunting_env.training.policy import load_run

    policy = DictPolicy(load_run(SHIPPED_POLICY))
    obs, _ = env.reset(seed=0)
    obs, *_ = env.step(policy(obs))
    assert set(obs) == set(env.agents)
