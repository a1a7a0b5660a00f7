"""Self-play through the command line, with resume, and the pools of opponents it plays."""

import json
import subprocess
import sys

import numpy as np
import pytest

from hunting_env import HuntingConfig
from hunting_env.baselines.registry import Pool
from hunting_env.training.runs.policy import LearnedPolicy
from hunting_env.training.runs.resolve import prey_policy, team_policy

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)

ROUND = ("--side", "both", "--scenario", "reactive", "--round-timesteps", "4000",
         "--eval-episodes", "2", "--no-progress-bar")  # fmt: skip


def train(*args):
    return subprocess.run(
        [sys.executable, "-m", "hunting_env.cli", "train", *args],
        capture_output=True,
        text=True,
        check=True,
    )


def test_self_play_runs_its_rounds_and_resumes_after_the_last(tmp_path):
    out = str(tmp_path / "sp")
    train(*ROUND, "--rounds", "2", "--out", out)
    folder = tmp_path / "sp" / "reactive" / "ppo_selfplay_s0"
    first = json.loads((folder / "selfplay.json").read_text())["rounds"]
    assert [r["round"] for r in first] == [1, 2]
    resumed = train(*ROUND, "--rounds", "3", "--out", out, "--resume")
    assert "self-play round 3 of 3 done" in resumed.stdout
    assert "round 1 of" not in resumed.stdout and "round 2 of" not in resumed.stdout
    rounds = json.loads((folder / "selfplay.json").read_text())["rounds"]
    assert rounds[:2] == first and rounds[2]["round"] == 3
    # each side goes on from its last round, and meets the other's past rounds
    assert [r["pursuers_steps"] for r in rounds] == sorted({r["pursuers_steps"] for r in rounds})
    assert [r["prey_steps"] for r in rounds] == sorted({r["prey_steps"] for r in rounds})
    assert rounds[2]["pursuers_opponents"][1:] == [
        str(tmp_path / "sp" / "reactive" / "ppo_selfplay_s0" / "rounds" / str(j) / "prey")
        for j in (1, 2)
    ]
    assert len(rounds[2]["prey_opponents"]) == 4  # the law and the team's rounds 1..3
    for k in (1, 2, 3):
        team = LearnedPolicy(folder / "rounds" / str(k) / "pursuers")
        prey = LearnedPolicy(folder / "rounds" / str(k) / "prey")
        assert (team.side, prey.side) == ("pursuers", "prey")
    leftovers = [p for p in (folder / "rounds").iterdir() if p.name.startswith(".")]
    assert leftovers == []  # every snapshot was written whole


def test_a_pool_size_keeps_the_latest_rounds_only(tmp_path):
    from hunting_env.training.population.selfplay import pool_rounds

    assert list(pool_rounds(3, 0)) == [1, 2, 3] and list(pool_rounds(3, 2)) == [2, 3]
    assert list(pool_rounds(0, 2)) == [] and list(pool_rounds(1, 5)) == [1]
    train(*ROUND, "--rounds", "3", "--pool-size", "1", "--out", str(tmp_path))
    folder = tmp_path / "reactive" / "ppo_selfplay_s0"
    rounds = json.loads((folder / "selfplay.json").read_text())["rounds"]
    assert rounds[2]["pursuers_opponents"] == ["reactive", str(folder / "rounds" / "2" / "prey")]
    assert rounds[2]["prey_opponents"] == ["cooperative", str(folder / "rounds" / "3" / "pursuers")]


def test_the_pursuers_pool_keeps_every_scripted_prey_named(tmp_path):
    train(*ROUND, "--rounds", "2", "--scripted-preys", "straight,random", "--out", str(tmp_path))
    folder = tmp_path / "reactive" / "ppo_selfplay_s0"
    rounds = json.loads((folder / "selfplay.json").read_text())["rounds"]
    assert rounds[0]["pursuers_opponents"] == ["straight", "random"]
    assert rounds[1]["pursuers_opponents"] == ["straight", "random", str(folder / "rounds/1/prey")]
    assert rounds[1]["prey_opponents"][0] == "cooperative"  # the team's pool is as it was
    refused = subprocess.run(
        [sys.executable, "-m", "hunting_env.cli", "train", *ROUND, "--scripted-preys", "fast"],
        capture_output=True,
        text=True,
    )
    assert refused.returncode == 2 and "--scripted-preys ['fast']: allowed" in refused.stderr


def test_a_pool_gives_each_episode_one_member():
    members = [
        lambda obs, k=k: np.full((len(obs), 1), float(k), dtype=np.float32) for k in range(3)
    ]
    actions = Pool(members)(np.zeros((7, 23)))
    assert actions[:, 0].tolist() == [0, 1, 2, 0, 1, 2, 0]
    with pytest.raises(ValueError, match="at least one"):
        Pool([])


def test_pools_by_name_mix_scripted_members():
    cfg = HuntingConfig(prey_mode="agent")
    pool = prey_policy("straight,reactive", cfg)
    assert isinstance(pool, Pool) and len(pool.members) == 2
    team = team_policy("cooperative,individual", cfg)
    assert isinstance(team, Pool) and team(np.zeros((4, 3, 12))).shape == (4, 3, 2)


def test_the_self_play_recipe_keeps_the_recipes_slots_at_one_team_size(tmp_path):
    import yaml

    from hunting_env.training.population.selfplay import pursuers_recipe
    from hunting_env.training.recipes.hyperparams import HYPERPARAMS_DIR, mixture_configs

    recipe = yaml.safe_load((HYPERPARAMS_DIR / "ppo.yml").read_text())["default"]
    derived = yaml.safe_load(pursuers_recipe("ppo", 3, 9_000_000, tmp_path).read_text())["default"]
    base = HuntingConfig()

    def slots(section):
        configs = mixture_configs(base, section["mixture"])
        return section["n_envs"] * sum(c.n_pursuers for c in configs)

    assert slots(derived) == slots(recipe)
    assert derived["mixture"]["n_pursuers"] == [3] and "prey_mode" not in derived["mixture"]
    assert derived["tolerance_curriculum"]["until"] == 3_000_000


def test_the_self_play_recipe_of_the_pursuers_may_be_named(tmp_path):
    import yaml

    from hunting_env.training.population.selfplay import pursuers_recipe
    from hunting_env.training.recipes.hyperparams import HYPERPARAMS_DIR

    named = pursuers_recipe("ppo", 3, 9_000_000, tmp_path, source="ppo_stopping")
    derived = yaml.safe_load(named.read_text())["default"]
    source = yaml.safe_load((HYPERPARAMS_DIR / "ppo_stopping.yml").read_text())["default"]
    assert derived["mixture"]["prey_speed"] == source["mixture"]["prey_speed"] == [0, 3, 10, 14]
    default = yaml.safe_load(pursuers_recipe("ppo", 3, 9_000_000, tmp_path).read_text())
    assert default["default"]["mixture"]["prey_speed"] == [10, 14]


def parameters(run):
    from stable_baselines3 import PPO

    policy = PPO.load(run / "model.zip", device="cpu").policy
    return np.concatenate([p.detach().numpy().ravel() for p in policy.parameters()])


def test_self_play_can_start_both_sides_from_trained_policies(tmp_path):
    from hunting_env.training import SHIPPED_POLICY, SHIPPED_PREY

    out = str(tmp_path / "sp")
    started = train(*ROUND, "--rounds", "1", "--out", out, "--seed", "3",
                    "--init", str(SHIPPED_POLICY), "--init-prey", str(SHIPPED_PREY))  # fmt: skip
    assert started.stdout.count("starting from the policy of") == 2
    record = tmp_path / "sp" / "reactive" / "ppo_selfplay_s3" / "selfplay.json"
    assert json.loads(record.read_text())["started_from"] == {
        "pursuers": str(SHIPPED_POLICY),
        "prey": str(SHIPPED_PREY),
    }
    fresh = str(tmp_path / "fresh")
    train(*ROUND, "--rounds", "1", "--out", fresh, "--seed", "3")
    for side, shipped in (("pursuers", SHIPPED_POLICY), ("prey", SHIPPED_PREY)):
        after = parameters(tmp_path / "sp" / "reactive" / "ppo_selfplay_s3" / "rounds/1" / side)
        scratch = parameters(
            tmp_path / "fresh" / "reactive" / "ppo_selfplay_s3" / "rounds/1" / side
        )
        target = parameters(shipped)
        # one round of a few thousand steps moves the started policy a little from where it
        # began; a policy trained from scratch for as long is nowhere near it
        assert np.abs(after - target).mean() < 0.1 * np.abs(scratch - target).mean()
    recipe = tmp_path / "sp" / "reactive" / "ppo_selfplay_s3" / "ppo_pursuers.yml"
    assert "tolerance_curriculum" not in recipe.read_text()  # a started team needs none


def test_init_refuses_a_run_of_the_other_side_or_another_network(tmp_path):
    from stable_baselines3 import PPO

    from hunting_env.training import SHIPPED_POLICY, SHIPPED_POLICY_V0, SHIPPED_PREY
    from hunting_env.training.recipes.starting_points import start_from

    with pytest.raises(ValueError, match="no model.zip"):
        start_from(None, tmp_path, "pursuers")
    with pytest.raises(ValueError, match="a prey run, and this run trains the pursuers"):
        start_from(None, SHIPPED_PREY, "pursuers")
    model = PPO.load(SHIPPED_POLICY / "model.zip", device="cpu")  # observation v1
    with pytest.raises(ValueError, match="does not fit this run's"):
        start_from(model, SHIPPED_POLICY_V0, "pursuers")  # observation v0: other sizes
    bad = subprocess.run(
        [sys.executable, "-m", "hunting_env.cli", "train", "--init-prey", str(SHIPPED_PREY)],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "use it with --side both" in bad.stderr
    both = subprocess.run(
        [
            sys.executable,
            "-m",
            "hunting_env.cli",
            "train",
            "--init",
            str(SHIPPED_POLICY),
            "--resume",
        ],
        capture_output=True,
        text=True,
    )
    assert both.returncode == 2 and "give one of them" in both.stderr


def test_self_play_checks_both_starting_points_before_training(tmp_path):
    from hunting_env.training import SHIPPED_POLICY, SHIPPED_PREY
    from hunting_env.training.train import main

    out = tmp_path / "runs"
    args = ["--side", "both", "--out", str(out), "--round-timesteps", "1000"]
    assert main([*args, "--init-prey", str(SHIPPED_POLICY)]) == 2
    assert main([*args, "--init", str(SHIPPED_PREY)]) == 2
    assert not list(out.rglob("model.zip"))  # no round of either side was trained
    with pytest.raises(SystemExit) as refused:  # a pursuers' recipe that does not exist
        main([*args, "--hyperparams", "mine.yml"])
    assert refused.value.code == 2


def test_self_play_trains_the_pursuers_on_the_recipe_named(tmp_path):
    train(*ROUND, "--rounds", "1", "--hyperparams", "ppo_stopping", "--out", str(tmp_path))
    folder = tmp_path / "reactive" / "ppo_selfplay_s0" / "rounds" / "1"
    pursuers = json.loads((folder / "pursuers" / "run.json").read_text())["hyperparams"]
    assert pursuers["mixture"]["prey_speed"] == [0, 3, 10, 14]  # the preys that stand too
    prey = json.loads((folder / "prey" / "run.json").read_text())["hyperparams"]
    assert prey["mixture"]["prey_speed"] == [10, 14]  # the prey's own recipe, ppo_prey.yml


def test_self_play_trains_both_sides_with_the_changes_set(tmp_path):
    # a prey that controls its speed, against every scripted prey: the straight one included
    train(*ROUND, "--rounds", "1", "--set", "prey_action=turn_and_speed", "--set",
          "prey_speed=12", "--scripted-preys", "straight,reactive,reactive_noisy,random",
          "--out", str(tmp_path))  # fmt: skip
    folder = tmp_path / "reactive" / "ppo_selfplay_s0" / "rounds" / "1"
    for side in ("pursuers", "prey"):
        record = json.loads((folder / side / "run.json").read_text())
        assert record["config"]["prey_action"] == "turn_and_speed"
        assert record["config"]["prey_speed"] == 12  # the recipes' mixed speeds are set aside
        assert "prey_speed" not in record["hyperparams"]["mixture"]
    prey = LearnedPolicy(folder / "prey")
    assert prey.action_size == 2  # acceleration and turn rate
    assert prey.prey_settings["prey_action"] == "turn_and_speed"
    assert prey(np.zeros((5, prey.obs_size), dtype=np.float32)).shape == (5, 2)


def test_a_started_team_keeps_its_curriculum_when_asked(tmp_path):
    from hunting_env.training import SHIPPED_POLICY
    from hunting_env.training.train import main

    with pytest.raises(SystemExit) as refused:  # nothing started: the option means nothing
        main([*ROUND, "--init-curriculum", "--out", str(tmp_path)])
    assert refused.value.code == 2
    train(*ROUND, "--rounds", "1", "--out", str(tmp_path), "--init", str(SHIPPED_POLICY),
          "--init-curriculum")  # fmt: skip
    folder = tmp_path / "reactive" / "ppo_selfplay_s0"
    recipe = (folder / "ppo_pursuers.yml").read_text()
    assert "tolerance_curriculum" in recipe and "until: 1333" in recipe  # a third of 4,000
    record = json.loads((folder / "rounds" / "1" / "pursuers" / "run.json").read_text())
    assert record["args"]["init_curriculum"] and record["args"]["init"] == str(SHIPPED_POLICY)


def test_a_training_pool_with_more_members_than_episodes_is_refused():
    from hunting_env.training.backends.sb3.train import make_vec_env

    cfg = HuntingConfig.from_scenario("reactive")
    preys = "straight,reactive,random"
    with pytest.raises(ValueError, match=r"a pool of 3 opponents over 2 episodes .* members 3-3"):
        make_vec_env(cfg, 2, {}, prey=preys)
    assert make_vec_env(cfg, 3, {}, prey=preys).num_envs == 9
    with pytest.raises(ValueError, match="a pool of 2 opponents over 1 episodes"):
        make_vec_env(cfg, 1, {}, prey_against="cooperative,individual")
    # validation may play a sample of the pool
    assert make_vec_env(cfg, 1, {}, eval_seed=2_000_000, prey=preys).num_envs == 3


def test_a_recipe_too_small_for_its_pool_is_a_one_line_error(tmp_path, capsys):
    from hunting_env.training.train import main as train_main

    recipe = tmp_path / "small.yml"
    recipe.write_text("default: {n_timesteps: 1000, n_envs: 2, n_steps: 8, batch_size: 16}\n")
    argv = ["--hyperparams", str(recipe), "--prey", "straight,reactive,random"]
    assert train_main([*argv, "--out", str(tmp_path), "--no-progress-bar"]) == 2
    error = capsys.readouterr().err
    assert "a pool of 3 opponents over 2 episodes" in error and "n_envs" in error
    assert len(error.strip().splitlines()) == 1
