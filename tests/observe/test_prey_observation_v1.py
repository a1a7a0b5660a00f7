"""The prey's observation version 1 (``prey_obs_version=1``): the nearest pursuers and a team
summary, the same size at every team size, against closed forms; the scripted preys through it;
and one learned prey, trained on two team sizes, playing every n = 3-8."""

import json
import subprocess
import sys

import numpy as np
import pytest

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines import CooperativeLyapunovPolicy
from hunting_env.baselines.prey_policies import PREY_POLICIES
from hunting_env.observe.prey_observation import (
    ABSENT_BLOCK,
    DISTANCE,
    blocks_end,
    prey_layout,
    prey_obs_fields,
    pursuer_blocks,
)
from hunting_env.observe.prey_team_summary import (
    GAP_COS,
    GAP_SIN,
    LARGEST_GAP,
    MEAN_DISTANCE,
    TEAM_FIELDS,
    TEAM_THREAT,
    TEAM_THREAT_COS,
    TEAM_THREAT_SIN,
)
from hunting_env.paper.episodes import play
from hunting_env.training.runs.policy import LearnedPolicy

V1 = {"prey_mode": "agent", "prey_obs_version": 1}


def _first_observation(cfg):
    sim = BatchedHunting(cfg, num_envs=1, seed=0)
    sim.reset()
    return sim.prey_observations()[0].astype(np.float64)


def test_the_layout_does_not_depend_on_the_team_size():
    sizes = {
        len(prey_obs_fields(**prey_layout(HuntingConfig(**V1, n_pursuers=n)))) for n in range(2, 33)
    }
    assert sizes == {2 + 3 * 7 + len(TEAM_FIELDS)}
    fields = prey_obs_fields(**prey_layout(HuntingConfig(**V1, prey_action="turn_and_speed")))
    assert fields[-8:] == (*TEAM_FIELDS, "OWN_SPEED")
    for n in (3, 8):
        cfg = HuntingConfig(**V1, n_pursuers=n)
        sim = BatchedHunting(cfg, num_envs=3, seed=1)
        sim.reset()
        low, high = sim.prey_observation_bounds()
        for _ in range(20):
            sim.step(np.random.default_rng(n).uniform(-1, 1, (3, n, 2)), prey_actions=np.ones(3))
            obs = sim.prey_observations()
            assert obs.shape == (3, 30) and ((obs >= low) & (obs <= high)).all()


def test_the_team_summary_equals_its_closed_form():
    # the prey at the origin heading along x; four pursuers at known bearings and distances
    pursuers = [(10.0, 0.0), (0.0, 20.0), (-5.0, 0.0), (5.0, -5.0)]
    cfg = HuntingConfig(
        **V1,
        n_pursuers=4,
        start="fixed",
        initial_prey=(0.0, 0.0, 0.0),
        initial_pursuers=tuple((x, y, 0.0, 0.0) for x, y in pursuers),
    )
    summary = _first_observation(cfg)[blocks_end(prey_layout(cfg)) :][: len(TEAM_FIELDS)]
    away = -np.array(pursuers)  # p - p_i, divided by |p - p_i|^2
    s = (away / (away**2).sum(-1, keepdims=True)).sum(0)
    size = cfg.r0 * np.hypot(*s)
    assert summary[TEAM_THREAT] == pytest.approx(size / (1 + size), abs=1e-6)
    angle = np.arctan2(s[1], s[0])
    assert summary[TEAM_THREAT_SIN] == pytest.approx(np.sin(angle), abs=1e-6)
    assert summary[TEAM_THREAT_COS] == pytest.approx(np.cos(angle), abs=1e-6)
    # the bearings -45, 0, 90, 180 degrees: the widest gap runs from 180 to 315, 135 degrees
    assert summary[LARGEST_GAP] == pytest.approx(3 / 8, abs=1e-6)
    assert summary[GAP_SIN] == pytest.approx(np.sin(11 * np.pi / 8), abs=1e-6)
    assert summary[GAP_COS] == pytest.approx(np.cos(11 * np.pi / 8), abs=1e-6)
    r = np.hypot(*np.array(pursuers).T)
    assert summary[MEAN_DISTANCE] == pytest.approx((r / (r + cfg.r0)).mean(), abs=1e-6)
    # the three nearest, nearest first: 5, 7.07 and 10 m
    blocks = pursuer_blocks(_first_observation(cfg)[: blocks_end(prey_layout(cfg))])
    nearest = np.array([5.0, np.hypot(5.0, 5.0), 10.0])
    assert blocks[:, DISTANCE] == pytest.approx(nearest / (nearest + cfg.r0), abs=1e-6)


def test_fewer_pursuers_than_blocks_read_as_absent():
    obs = _first_observation(HuntingConfig(**V1, n_pursuers=2))
    blocks = pursuer_blocks(obs[: blocks_end(prey_layout(HuntingConfig(**V1, n_pursuers=2)))])
    assert np.array_equal(blocks[2], ABSENT_BLOCK)
    assert (blocks[:2, DISTANCE] < 1.0).all()


@pytest.mark.parametrize("mode", ["reactive", "reactive_noisy"])
def test_the_scripted_preys_act_through_version_1_as_the_built_in_ones(mode):
    base = HuntingConfig(prey_mode=mode, n_pursuers=5, terminate_on_capture=False)
    agent = base.replace(**V1)
    policy = PREY_POLICIES[mode](agent)
    turns = getattr(policy, "random_turns", None)
    paths = []
    for cfg, prey in ((base, None), (agent, policy)):
        sim = BatchedHunting(cfg, num_envs=4, seed=11, backend="numpy")
        obs = sim.reset()
        if turns is not None and prey is not None:
            turns.start(sim.state.noise_key, sim.state.prey_random_turn)
        law = CooperativeLyapunovPolicy(cfg)
        for _ in range(200):
            action = None if prey is None else prey(sim.prey_observations())
            obs = sim.step(law(obs), prey_actions=action).obs
        paths.append(sim.state.bodies.copy())
    assert np.abs(paths[0] - paths[1]).max() < 1e-2


@pytest.fixture(scope="module")
def prey_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("prey_v1")
    recipe = out / "prey_v1.yml"
    recipe.write_text(
        "default: &default\n"
        "  n_timesteps: 4096\n  stages: []\n  policy: MlpPolicy\n  n_envs: 8\n"
        "  env_kwargs: {obs_version: 1, prey_obs_version: 1, prey_action: turn_and_speed,"
        " prey_v_max: 20.0}\n"
        "  mixture: {n_pursuers: [3, 5]}\n  validation: []\n"
        "  normalize: {norm_obs: false, norm_reward: true, gamma: 0.99}\n"
        "  n_steps: 128\n  batch_size: 512\n  n_epochs: 1\n"
        "  policy_kwargs: {net_arch: [16, 16]}\n"
        "reactive: {<<: *default}\n"
    )
    done = subprocess.run(
        [
            sys.executable, "-m", "hunting_env.training.train", "--side", "prey",
            "--hyperparams", str(recipe), "--scenario", "reactive", "--seed", "2",
            "--eval-episodes", "2", "--no-progress-bar", "--out", str(out),
        ],
        capture_output=True,
        text=True,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    return out / "reactive" / "ppo_prey_s2"


@pytest.mark.slow
def test_one_learned_prey_plays_every_team_size(prey_run):
    prey = LearnedPolicy(prey_run)
    assert prey.prey_settings == {
        "prey_obs_version": 1,
        "prey_obs_nearest": 3,
        "prey_action": "turn_and_speed",
    }
    assert prey.obs_size == 31 and prey.action_size == 2
    for n in range(3, 9):
        cfg = HuntingConfig.from_scenario("reactive", n_pursuers=n, obs_version=1, max_cycles=40)
        scores = play(cfg, CooperativeLyapunovPolicy(cfg), 3, seed=0, prey_policy=prey)
        assert len(scores.success) == 3
    # the run's observation and action reach the prey however its task was written
    sim = BatchedHunting(cfg.replace(prey_mode="agent", **prey.prey_settings), num_envs=2, seed=0)
    sim.reset()
    actions = prey(sim.prey_observations())
    assert actions.shape == (2, 2) and np.isfinite(actions).all()
    with pytest.raises(ValueError, match="prey trained with prey_obs_version=1"):
        prey(np.zeros((2, 23), dtype=np.float32))


def test_crossplay_plays_the_prey_at_every_team_size(prey_run, tmp_path):
    from hunting_env.cli import main as cli

    argv = ["evaluate", "--crossplay", "--policy", "cooperative", "--prey", "reactive",
            "--learned-prey", f"v1={prey_run}", "--team-sizes", "3", "8", "--episodes", "3",
            "--set", "max_cycles=40", "--out", str(tmp_path)]  # fmt: skip
    assert cli(argv) == 0
    rows = json.loads((tmp_path / "crossplay.json").read_text())["rows"]
    assert sorted((row["team_size"], row["prey"]) for row in rows) == [
        (3, "reactive"), (3, "v1"), (8, "reactive"), (8, "v1"),
    ]  # fmt: skip
    assert (tmp_path / "crossplay_n8.png").stat().st_size > 0
    assert "'n_pursuers': 8" in (tmp_path / "crossplay.md").read_text()
