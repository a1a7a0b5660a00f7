"""The shipped policies: each reproduces its recorded actions, and the newest is the recipe's."""

import json

import numpy as np
import pytest
from recipe_pins import as_recorded

from hunting_env.training.runs.policy import LearnedPolicy


@pytest.mark.parametrize("name", ["SHIPPED_POLICY", "SHIPPED_POLICY_V1"])
def test_the_shipped_policy_reproduces_its_recorded_actions(name):
    from hunting_env import training
    from hunting_env.training.population.ship import record_actions

    shipped = getattr(training, name)
    record = np.load(shipped / "recorded_actions.npz")
    policy = LearnedPolicy(shipped)
    assert policy.obs_version == 1 and policy.record["timesteps"] >= 30_000_000
    assert policy.record["train_configs"] == 16  # the recipe's mixture
    assert record["observations"].shape == (8, 3, 19)
    assert np.allclose(policy(record["observations"]), record["actions"], atol=1e-5)
    # the recorded observations are the seeded episode's: replaying it gives them again
    again = record_actions(policy)
    assert np.allclose(again["observations"], record["observations"], atol=1e-5)


def test_the_shipped_policy_was_trained_with_the_recipe_as_it_stands():
    from hunting_env.training import SHIPPED_POLICY
    from hunting_env.training.recipes.hyperparams import load_hyperparams

    record = LearnedPolicy(SHIPPED_POLICY).record
    recipe = json.loads(json.dumps(load_hyperparams("ppo", "mixed", None), default=str))
    # a changed ppo.yml needs a newly shipped policy
    assert record["hyperparams"] == as_recorded(recipe)


def test_the_v0_policy_still_loads_and_reproduces_its_recorded_actions():
    from hunting_env.training import SHIPPED_POLICY_V0 as SHIPPED_POLICY

    record = np.load(SHIPPED_POLICY / "recorded_actions.npz")
    policy = LearnedPolicy(SHIPPED_POLICY)
    assert policy.obs_version == 0
    assert policy.record["args"]["scenario"] == "mixed" and policy.record["timesteps"] >= 5_000_000
    actions = policy(record["observations"])
    assert actions.shape == record["actions"].shape == (8, 3, 2)
    assert np.allclose(actions, record["actions"], atol=1e-5)


@pytest.mark.parametrize("name", ["SHIPPED_PREY", "SHIPPED_SELFPLAY_PREY"])
def test_the_shipped_preys_reproduce_their_recorded_actions(name):
    from hunting_env import training
    from hunting_env.training.population.ship import record_actions

    shipped = getattr(training, name)
    record = np.load(shipped / "recorded_actions.npz")
    policy = LearnedPolicy(shipped)
    assert policy.side == "prey" and policy.record["timesteps"] >= 5_000_000
    assert "cooperative" in policy.record["args"]["pursuers"].split(",")
    assert record["observations"].shape == (8, 23) and record["actions"].shape == (8, 1)
    assert np.allclose(policy(record["observations"]), record["actions"], atol=1e-5)
    again = record_actions(policy)  # the seeded episode, played again, gives them again
    # float32 matrix kernels differ in the last bit from one CPU to another, and 175 steps of
    # pursuit amplify that: the early steps agree to 1e-6, the last ones to 1e-3 (measured
    # 9e-5 on a machine other than the recording's)
    assert np.allclose(again["observations"][:4], record["observations"][:4], atol=1e-6)
    assert np.allclose(again["observations"], record["observations"], atol=1e-3)


def test_the_shipped_self_play_team_reproduces_its_recorded_actions_and_its_rounds():
    from hunting_env.training import SHIPPED_SELFPLAY_TEAM
    from hunting_env.training.population.ship import record_actions

    record = np.load(SHIPPED_SELFPLAY_TEAM / "recorded_actions.npz")
    policy = LearnedPolicy(SHIPPED_SELFPLAY_TEAM)
    assert policy.side == "pursuers" and policy.obs_version == 1
    assert np.allclose(policy(record["observations"]), record["actions"], atol=1e-5)
    again = record_actions(policy)
    assert np.allclose(again["observations"], record["observations"], atol=1e-5)
    selfplay = json.loads((SHIPPED_SELFPLAY_TEAM / "selfplay.json").read_text())
    rounds = selfplay["rounds"]
    # recorded as the command was typed in 0.3, when the runs shipped under training/shipped/
    assert selfplay["started_from"]["pursuers"] == "training/shipped/ppo_v5"
    # the team trained in every round, against the scripted prey and every earlier round's prey
    assert policy.record["timesteps"] == rounds[-1]["pursuers_steps"]
    assert len(rounds[-1]["pursuers_opponents"]) == len(rounds)


def test_the_shipped_fast_prey_replays_its_actions_and_plays_every_team_size():
    from hunting_env import HuntingConfig
    from hunting_env.baselines import make_policy
    from hunting_env.paper.episodes import play
    from hunting_env.training import SHIPPED_FAST_PREY
    from hunting_env.training.population.ship import record_actions

    prey = LearnedPolicy(SHIPPED_FAST_PREY)
    assert prey.side == "prey"
    assert prey.prey_settings == {
        "prey_obs_version": 1, "prey_obs_nearest": 3, "prey_action": "turn_and_speed"
    }  # fmt: skip
    assert (
        prey.record["config"]["prey_speed"] == 20.0 and prey.record["args"]["scenario"] == "arena"
    )
    record = np.load(SHIPPED_FAST_PREY / "recorded_actions.npz")
    assert record["actions"].shape == (8, 2)
    assert np.allclose(prey(record["observations"]), record["actions"], atol=1e-5)
    again = record_actions(prey)
    assert np.allclose(again["observations"][:4], record["observations"][:4], atol=1e-6)
    for n in range(3, 9):  # one policy, one observation size, every team size
        cfg = HuntingConfig.from_scenario("arena", n_pursuers=n, prey_speed=20.0)
        scores = play(cfg, make_policy("cooperative", cfg), 2, seed=5, prey_policy=prey)
        assert scores.success.shape == (2,) and np.isfinite(scores.formation_error).all()


def test_the_shipped_speed_prey_replays_its_actions_and_stops_to_escape():
    from hunting_env import BatchedHunting, HuntingConfig
    from hunting_env.model.dynamics import V
    from hunting_env.training import SHIPPED_POLICY, SHIPPED_SPEED_PREY
    from hunting_env.training.population.ship import record_actions
    from hunting_env.training.runs.resolve import team_policy

    prey = LearnedPolicy(SHIPPED_SPEED_PREY)
    assert prey.side == "prey" and prey.record["args"]["pursuers"].endswith("shipped/ppo_v5")
    assert prey.prey_settings["prey_action"] == "turn_and_speed"
    record = np.load(SHIPPED_SPEED_PREY / "recorded_actions.npz")
    assert record["actions"].shape == (8, 2)
    assert np.allclose(prey(record["observations"]), record["actions"], atol=1e-5)
    again = record_actions(prey)
    assert np.allclose(again["observations"][:4], record["observations"][:4], atol=1e-6)
    # against the team it was trained to beat it slows to a standstill and is never captured
    cfg = HuntingConfig.from_scenario(
        "reactive", prey_mode="agent", prey_action="turn_and_speed", prey_obs_version=1,
        obs_version=1, max_cycles=300,
    )  # fmt: skip
    team = team_policy(str(SHIPPED_POLICY), cfg)
    sim = BatchedHunting(cfg, num_envs=4, seed=9_100_000, autoreset=False)
    sim.reset()
    captured, speeds = np.zeros(4, dtype=bool), []
    for _ in range(300):
        result = sim.step(team(sim.observations()), prey_actions=prey(sim.prey_observations()))
        captured |= result.terminated
        speeds.append(sim.state.bodies[:, -1, V].copy())
    assert not captured.any()
    # it could run at 10 m/s, as the scripted preys do; it spends its time at a standstill
    speeds = np.array(speeds)[100:]
    assert (speeds < 1.0).mean() > 0.4 and speeds.mean() < 0.4 * cfg.prey_speed


def replayed_team(run) -> LearnedPolicy:
    """A shipped pursuer team (observation version 1) once it has replayed its recorded actions
    and the recorded episode's first observations."""
    from hunting_env.training.population.ship import record_actions

    policy = LearnedPolicy(run)
    assert policy.side == "pursuers" and policy.obs_version == 1
    record = np.load(run / "recorded_actions.npz")
    assert np.allclose(policy(record["observations"]), record["actions"], atol=1e-5)
    again = record_actions(policy)
    assert np.allclose(again["observations"][:4], record["observations"][:4], atol=1e-6)
    return policy


def test_the_shipped_speed_self_play_team_replays_its_actions_and_captures_the_stopping_prey():
    from hunting_env import HuntingConfig
    from hunting_env.paper.episodes import play
    from hunting_env.training import SHIPPED_POLICY, SHIPPED_SELFPLAY_SPEED_TEAM, SHIPPED_SPEED_PREY
    from hunting_env.training.runs.resolve import team_policy

    policy = replayed_team(SHIPPED_SELFPLAY_SPEED_TEAM)
    selfplay = json.loads((SHIPPED_SELFPLAY_SPEED_TEAM / "selfplay.json").read_text())
    rounds = selfplay["rounds"]
    assert policy.record["timesteps"] == rounds[-1]["pursuers_steps"]
    assert policy.record["hyperparams"]["mixture"]["prey_speed"][:2] == [0, 3]  # preys that stand
    # the prey that stops escapes the shipped PPO team every time; this team captures it
    cfg = HuntingConfig.from_scenario(
        "reactive", prey_mode="agent", prey_action="turn_and_speed", prey_obs_version=1,
        obs_version=1,
    )  # fmt: skip
    prey = LearnedPolicy(SHIPPED_SPEED_PREY)
    captured = {
        name: play(cfg, team_policy(str(run), cfg), 8, seed=9_100_000, prey_policy=prey).success
        for name, run in (("ppo", SHIPPED_POLICY), ("speed", SHIPPED_SELFPLAY_SPEED_TEAM))
    }
    assert captured["ppo"].sum() == 0 and captured["speed"].sum() >= 3


def test_the_shipped_psro_team_replays_its_actions_and_was_cloned_then_trained_on_its_pool():
    from hunting_env.training import SHIPPED_PSRO_TEAM
    from hunting_env.training.recipes.hyperparams import load_hyperparams

    policy = replayed_team(SHIPPED_PSRO_TEAM)
    run = policy.record
    # no trained team to start from: the scripted law cloned, then the recipe as it stands
    assert run["clone"]["policy"] == "cooperative_feedforward" and not run["args"]["init"]
    recipe = json.loads(json.dumps(load_hyperparams("ppo", "reactive", "ppo_clone_pool")))
    recipe["env_kwargs"].update(prey_action="turn_and_speed", prey_obs_version=1)  # its --set
    assert run["hyperparams"] == as_recorded(recipe)
    # the pool: the four scripted preys and the best responses to earlier teams
    pool = run["args"]["prey"].split(",")
    assert pool[:4] == ["straight", "reactive", "reactive_noisy", "random"] and len(pool) <= 16
    assert len(pool) - 4 >= 8 and run["args"]["set"] == [
        "prey_action=turn_and_speed", "prey_obs_version=1",
    ]  # fmt: skip


@pytest.mark.parametrize("prey", ["straight", "reactive", "reactive_noisy", "random", "learned"])
def test_the_shipped_psro_team_captures_the_scripted_preys_and_the_prey_that_stops(prey):
    from hunting_env import HuntingConfig
    from hunting_env.paper.episodes import play
    from hunting_env.training import SHIPPED_PSRO_TEAM, SHIPPED_SPEED_PREY
    from hunting_env.training.runs.resolve import team_policy

    speed_control = {"prey_action": "turn_and_speed", "prey_obs_version": 1, "obs_version": 1}
    if prey == "learned":  # it escapes the shipped PPO team every time (the test above)
        cfg = HuntingConfig.from_scenario("reactive", prey_mode="agent", **speed_control)
        prey_policy = LearnedPolicy(SHIPPED_SPEED_PREY)
    else:
        cfg = HuntingConfig.from_scenario("reactive", prey_mode=prey, **speed_control)
        prey_policy = None
    team = team_policy(str(SHIPPED_PSRO_TEAM), cfg)
    captured = play(cfg, team, 8, seed=9_100_000, prey_policy=prey_policy).success
    assert captured.sum() >= 7
