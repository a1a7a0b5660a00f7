"""What outside users hit in the newer surfaces (the world, sensing, the prey, TorchRL,
self-play): learned teams in the world, by name; sensing switched on mid-run; clean capture."""

import gymnasium as gym
import numpy as np
import pytest

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.observe.observation import obs_fields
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
    from hunting_env.envs.vec_env import PreyVecEnv
    from hunting_env.training.runs.policy import load_run

    venv = PreyVecEnv(scenario="obstacles", num_episodes=3, pursuers=[load_run(SHIPPED_POLICY)])
    assert venv.configs[0].obs_version == 1 and venv.configs[0].obs_obstacles > 0
    obs = venv.reset()
    for _ in range(3):
        venv.step_async(np.zeros((3, 1), dtype=np.float32))
        obs, rewards, _, _ = venv.step_wait()
    assert obs.shape[0] == 3 and np.isfinite(rewards).all()


def test_the_gym_prey_view_plays_a_version_1_team():
    from hunting_env.training.runs.policy import load_run

    team = load_run(SHIPPED_POLICY)
    env = gym.make("hunting_env/HuntingPrey-v0", pursuers=team).unwrapped
    assert env.config.obs_version == 1
    obs, _ = env.reset(seed=0)
    obs, reward, *_ = env.step(np.zeros(1, dtype=np.float32))
    assert env.observation_space.contains(obs) and np.isfinite(reward)


def test_a_prey_run_is_not_a_pursuer_team():
    from hunting_env.training.runs.resolve import team_policy

    with pytest.raises(ValueError, match="trained the prey, not a pursuer team"):
        team_policy(str(SHIPPED_PREY), HuntingConfig(prey_mode="agent"))


def test_an_environment_given_a_run_folder_says_where_runs_are_loaded():
    # the environments take policies; a trained run's folder is loaded above them
    from hunting_env.envs.vec_env import HuntingVecEnv, PreyVecEnv

    with pytest.raises(ValueError, match="hunting_env.training.runs.resolve.team_policy"):
        PreyVecEnv(num_episodes=1, pursuers=str(SHIPPED_POLICY))
    with pytest.raises(ValueError, match="is a folder; load a trained run first"):
        gym.make("hunting_env/HuntingPrey-v1", pursuers=str(SHIPPED_POLICY))
    with pytest.raises(ValueError, match="hunting_env.training.runs.resolve.prey_policy"):
        HuntingVecEnv(num_episodes=1, prey=str(SHIPPED_PREY))


def test_the_shipped_team_is_fed_its_fields_by_name_in_the_world():
    from hunting_env.observe.observation import FieldSelection, fit_policy
    from hunting_env.training.runs.policy import load_run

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
    from hunting_env.envs.vec_env import HuntingVecEnv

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
    from hunting_env.paper.episodes import play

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
    from hunting_env.training.runs.policy import load_run

    policy = DictPolicy(load_run(SHIPPED_POLICY))
    obs, _ = env.reset(seed=0)
    obs, *_ = env.step(policy(obs))
    assert set(obs) == set(env.agents)


@pytest.mark.parametrize("name", ["obstacles", "arena", "delayed", "ring_comm", "mixed_team"])
def test_the_scripted_reactive_prey_policy_is_the_built_in_prey_in_the_world(name):
    from hunting_env.baselines import CooperativeLyapunovPolicy
    from hunting_env.baselines.prey_policies import ReactivePrey

    base = HuntingConfig.from_scenario(name, terminate_on_capture=False)
    assert base.prey_mode == "reactive"

    def path(cfg, prey=None):
        sim = BatchedHunting(cfg, num_envs=4, seed=11, backend="numpy")
        obs, law, bodies = sim.reset(), CooperativeLyapunovPolicy(cfg), []
        for _ in range(300):
            actions = None if prey is None else prey(sim.prey_observations())
            obs = sim.step(law(obs), prey_actions=actions).obs
            bodies.append(sim.state.bodies[:, -1, :2].copy())
        return np.array(bodies)

    built_in = path(base)
    agent = path(base.replace(prey_mode="agent"), ReactivePrey(base))
    assert np.abs(built_in - agent).max() < 1e-2


def test_the_prey_observes_the_world_it_avoids():
    from hunting_env.observe.prey_observation import WORLD_THREAT_FIELDS, prey_obs_fields

    cfg = HuntingConfig.from_scenario("obstacles", prey_mode="agent")
    env = hunting_env.parallel_env(config=cfg)
    obs, _ = env.reset(seed=0)
    assert obs["prey_0"].shape == (len(prey_obs_fields(3, world=True)),)
    assert prey_obs_fields(3, world=True)[-3:] == WORLD_THREAT_FIELDS
    assert env.observation_space("prey_0").contains(obs["prey_0"])
    plain = hunting_env.parallel_env(prey_mode="agent")
    assert plain.observation_space("prey_0").shape == (23,)


def test_closing_one_environment_leaves_another_one_drawing():
    pytest.importorskip("pygame")
    first = hunting_env.parallel_env(render_mode="rgb_array", render_size=64)
    second = hunting_env.parallel_env(render_mode="rgb_array", render_size=64)
    first.reset(seed=0)
    second.reset(seed=0)
    first.render()
    second.render()
    first.close()
    frame = second.render()
    assert frame.shape == (64, 64, 3) and frame.std() > 0


def test_a_boolean_mask_resets_its_true_slots_and_fractions_are_refused():
    sim = BatchedHunting(HuntingConfig(), 3, seed=0)
    sim.reset()
    for _ in range(5):
        sim.step(np.zeros((3, 3, 2)))
    sim.reset(np.array([False, False, True]))
    assert sim.state.step.tolist() == [5, 5, 0]
    with pytest.raises(ValueError, match="integer slot indices"):
        sim.reset([1.7])
    with pytest.raises(ValueError, match=r"mask of shape \(3,\)"):
        sim.reset(np.array([True, False]))


def test_the_arena_start_check_counts_the_prey_where_it_starts():
    with pytest.raises(ValueError, match="prey's start"):
        HuntingConfig(arena_half_width=100, robot_radius=0.5, initial_prey=(90, 90, 0))
    HuntingConfig(arena_half_width=100, robot_radius=0.5, initial_prey=(20, -20, 0))


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_the_worlds_geometry_cannot_change_under_running_episodes(backend):
    cfg = HuntingConfig.from_scenario("arena", obstacle_count=4)
    sim = BatchedHunting(cfg, 2, seed=0, backend=backend)
    sim.reset()
    for change in ({"arena_half_width": 80.0}, {"robot_radius": 2.0}):
        with pytest.raises(ValueError, match="the world's geometry"):
            sim.reconfigure(cfg.replace(**change))
    sim.reconfigure(cfg.replace(capture_tol_r=2.0))  # what a curriculum changes still goes


def test_torchrl_refuses_batches_and_reconfigurations_of_two_layouts():
    pytest.importorskip("torchrl")
    from hunting_env.envs.torchrl_env import HuntingTorchRLEnv

    env = HuntingTorchRLEnv(num_envs=2, seed=0)
    with pytest.raises(ValueError, match="global state"):
        env.reconfigure([HuntingConfig(comm_graph="ring")])
    with pytest.raises(ValueError, match="global states differ"):
        HuntingTorchRLEnv([HuntingConfig(), HuntingConfig(comm_graph="ring")], num_envs=2)
    walls = HuntingConfig.from_scenario("arena")
    rocks = HuntingConfig.from_scenario("obstacles", obs_obstacles=1)
    with pytest.raises(ValueError, match="observe different fields"):
        HuntingTorchRLEnv([walls, rocks], num_envs=2)
    from hunting_env.envs.vec_env import HuntingVecEnv

    with pytest.raises(ValueError, match="observe different fields"):
        HuntingVecEnv([walls, rocks], num_episodes=2)


@pytest.mark.parametrize("seed", [True, "3", 3.0])
def test_every_face_refuses_seeds_that_are_not_integers_alike(seed):
    pytest.importorskip("torchrl")
    from hunting_env.envs.torchrl_env import HuntingTorchRLEnv

    with pytest.raises(ValueError, match="seed="):
        HuntingTorchRLEnv(num_envs=1, seed=seed)
    with pytest.raises(ValueError, match="seed="):
        HuntingTorchRLEnv(num_envs=1).set_seed(seed)
    for name in ("HuntingCentralized-v1", "HuntingSinglePursuer-v0", "HuntingPrey-v0"):
        with pytest.raises(ValueError, match="seed="):
            gym.make(f"hunting_env/{name}").unwrapped.reset(seed=seed)


def test_prey_vec_env_stepped_before_reset_says_so():
    from hunting_env.envs.vec_env import PreyVecEnv

    venv = PreyVecEnv(num_episodes=2)
    venv.step_async(np.zeros((2, 1)))
    with pytest.raises(RuntimeError, match=r"call reset\(\) first"):
        venv.step_wait()


def test_config_values_that_look_like_numbers_are_named():
    assert HuntingConfig(a_max=np.array(5.0)).a_max == 5.0
    with pytest.raises(ValueError, match="sensing_noise"):
        HuntingConfig(sensing_noise={"ERR_R": True})
    for name in ("reward_collision_weight", "reward_error_weight", "capture_bonus"):
        with pytest.raises(ValueError, match=name):
            HuntingConfig(**{name: 1e308})


@pytest.mark.parametrize("version", [1, 2])
def test_rewards_stay_finite_at_the_largest_weights(version):
    from hunting_env.config import MAX_REWARD_WEIGHT
    from hunting_env.config.sections import REWARD_WEIGHTS

    weights = (*REWARD_WEIGHTS[version], "reward_control_weight")
    heavy = {name: MAX_REWARD_WEIGHT for name in weights}
    cfg = HuntingConfig.from_scenario(
        "obstacles", n_pursuers=8, obstacle_count=32, reward_version=version, **heavy
    )
    sim = BatchedHunting(cfg, 8, seed=0)
    sim.reset()
    rng = np.random.default_rng(0)
    for _ in range(50):
        out = sim.step(rng.uniform(-1, 1, (8, 8, 2)))
        assert np.isfinite(out.rewards).all()


def test_the_cores_observations_cannot_be_written_through():
    sim = BatchedHunting(HuntingConfig(prey_mode="agent"), 2, seed=0)
    sim.reset()
    out = sim.step(np.zeros((2, 3, 2)), prey_actions=np.zeros(2))
    before = sim.global_state().copy()
    for array in (out.obs, sim.observations(), out.prey_obs, sim.prey_observations()):
        with pytest.raises(ValueError, match="read-only"):
            array[...] = 7.0
    assert np.array_equal(sim.global_state(), before)


def test_version_1_tasks_noise_every_measured_field():
    from hunting_env.config.scenarios import SENSOR_NOISE
    from hunting_env.observe.observation import measured_fields

    cfg = HuntingConfig.from_scenario("noisy_sensing", obs_version=1)
    noisy = {name for name, sigma in cfg.sensing_noise if sigma > 0}
    assert noisy == set(measured_fields(cfg)) - {"INV_TEAM_SIZE"} == set(SENSOR_NOISE)
    exact = HuntingConfig(obs_version=1, prey_mode="reactive")
    a = BatchedHunting(cfg, 64, seed=3).reset()
    b = BatchedHunting(exact, 64, seed=3).reset()
    fields = measured_fields(cfg)
    for name in ("FINE_ERR_R", "PREY_HEADING_SIN", "ALONG_VELOCITY"):
        k = fields.index(name)
        assert np.abs(a[..., k] - b[..., k]).max() > 0.0, name
    # a version-0 task of the same scenario noises its eleven fields, as before
    assert BatchedHunting(HuntingConfig.from_scenario("noisy_sensing"), 2).reset().shape[-1] == 12


def test_the_success_figure_names_its_axes_and_its_title():
    from hunting_env.training.evaluate import evaluate, success_figure

    rows = evaluate({"cooperative": [lambda cfg: __import__("hunting_env").baselines.POLICIES[
        "cooperative"](cfg)]}, ["straight"], episodes=2)  # fmt: skip
    axes = success_figure(rows).axes[0]
    assert axes.get_xlabel() == "scenario" and axes.get_ylabel() == "success rate"
    assert "95% intervals" in axes.get_title()


def test_the_renderers_legend_names_the_agents():
    from hunting_env.envs.render import legend_names

    env = hunting_env.parallel_env(n_pursuers=4)
    assert legend_names(4) == [*env.possible_agents, "prey"]


@pytest.mark.parametrize("module", ["hunting_env.speed.world_speed", "hunting_env.paper.contacts"])
def test_scripts_name_themselves_in_their_usage(module):
    import subprocess
    import sys

    result = subprocess.run(
        [sys.executable, "-m", module, "--help"], capture_output=True, text=True, check=True
    )
    assert result.stdout.startswith(f"usage: python -m {module}")


def test_train_help_needs_no_learning_library_and_lists_rllibs_options():
    import subprocess
    import sys

    code = (
        "import sys; sys.modules['stable_baselines3'] = None; sys.modules['torch'] = None\n"
        "from hunting_env.cli import main; main(['train', '--help'])"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "--round-timesteps" in result.stdout and "--prey-agent" in result.stdout
    assert "--iterations" in result.stdout and "whole rollouts" in result.stdout


def test_the_rllib_script_without_ray_is_one_line():
    import importlib.util
    import subprocess
    import sys

    if importlib.util.find_spec("ray") is not None:
        pytest.skip("ray is installed here; tests_rllib covers the script")
    result = subprocess.run(
        [sys.executable, "-m", "hunting_env.training.backends.rllib.train"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2 and "ray is not installed" in result.stderr
    assert "Traceback" not in result.stderr
