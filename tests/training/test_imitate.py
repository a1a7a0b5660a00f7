"""A recipe's ``clone``: DAgger from a scripted team before PPO (training/imitate.py)."""

import json

import numpy as np
import pytest

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines.registry import make_policy
from hunting_env.training.recipes.hyperparams import HyperparamError, load_hyperparams
from hunting_env.training.recipes.imitate import discounted_returns
from hunting_env.training.runs.policy import LearnedPolicy
from hunting_env.training.train import main as train_main

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)

CLONE_RECIPE = (
    "default: {{n_timesteps: 100000, n_envs: 2, n_steps: 32, batch_size: 64, n_epochs: 1,\n"
    "  env_kwargs: {{obs_version: 1, terminate_on_capture: true, capture_bonus: 100.0}},\n"
    "  mixture: {{n_pursuers: [3, 4], prey_speed: [0.0, 10.0]}}, validation: [reactive],\n"
    "  learning_rate: 1.0e-6, policy_kwargs: {{net_arch: [64, 64], log_std_init: -1.6}},\n"
    "  clone: {clone}}}\n"
)
"""Four configurations, 28 slots; PPO's one rollout at a learning rate that leaves the clone."""

CLONE = (
    "{policy: cooperative_feedforward, rounds: 3, steps: 64, epochs: 50, batch_size: 256, "
    "learning_rate: 3.0e-3}"
)


def train_cloned(tmp_path, seed=0, name="clone"):
    recipe = tmp_path / "clone.yml"
    recipe.write_text(CLONE_RECIPE.format(clone=CLONE))
    out = tmp_path / name
    argv = ["--hyperparams", str(recipe), "--scenario", "reactive", "--timesteps", "896"]
    argv += ["--seed", str(seed), "--eval-episodes", "2", "--out", str(out), "--no-progress-bar"]
    assert train_main(argv) == 0
    return out / "reactive" / f"ppo_s{seed}"


def law_gap(policy, cfg, seed=5):
    """Mean squared difference to the law's actions along the law's own episodes."""
    law = make_policy("cooperative_feedforward", cfg)
    sim = BatchedHunting(cfg, num_envs=4, seed=seed)
    obs, gaps = sim.reset(), []
    for _ in range(60):
        wanted = law(obs)
        gaps.append(np.mean((np.asarray(policy(obs)) - wanted) ** 2))
        obs = sim.step(wanted).obs
    return float(np.mean(gaps))


@pytest.fixture(scope="module")
def cloned(tmp_path_factory):
    return train_cloned(tmp_path_factory.mktemp("runs"))


def test_the_first_policy_plays_like_the_law_it_was_cloned_from(cloned, tmp_path):
    """The recipe normalises observations (its default): the law is labelled on them as they
    are, the policy fitted on them normalised."""
    record = json.loads((cloned / "run.json").read_text())
    fitted = record["clone"]["rounds_fitted"]
    assert [r["round"] for r in fitted] == [1, 2, 3] and fitted[-1]["labels"] == 3 * 64 * 28
    assert record["hyperparams"]["clone"]["policy"] == "cooperative_feedforward"
    cfg = HuntingConfig.from_scenario("reactive", obs_version=1, n_pursuers=4)
    clone_gap = law_gap(LearnedPolicy(cloned), cfg)
    # the same recipe without the clone: PPO's random start
    recipe = tmp_path / "plain.yml"
    recipe.write_text(CLONE_RECIPE.format(clone="null"))
    argv = ["--hyperparams", str(recipe), "--scenario", "reactive", "--timesteps", "896"]
    argv += ["--eval-episodes", "2", "--out", str(tmp_path), "--no-progress-bar"]
    assert train_main(argv) == 0
    plain = json.loads((tmp_path / "reactive" / "ppo_s0" / "run.json").read_text())
    assert plain["clone"] is None
    random_gap = law_gap(LearnedPolicy(tmp_path / "reactive" / "ppo_s0"), cfg)
    assert clone_gap < 0.1 and clone_gap < random_gap / 3


def test_the_same_seed_clones_the_same_policy(cloned, tmp_path):
    again = train_cloned(tmp_path, name="again")
    first, second = LearnedPolicy(cloned), LearnedPolicy(again)
    obs = np.random.default_rng(0).uniform(-1, 1, (50, 19)).astype(np.float32)
    assert np.array_equal(first(obs), second(obs))
    records = [json.loads((run / "run.json").read_text())["clone"] for run in (cloned, again)]
    assert records[0]["rounds_fitted"] == records[1]["rounds_fitted"]


def test_discounted_returns_stop_at_episode_ends_and_bootstrap_the_rest():
    rewards = np.array([[1.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    dones = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    returns = discounted_returns(rewards, dones, np.array([10.0, 10.0]), 0.5)
    assert returns[:, 0].tolist() == [1.5, 1.0, 6.0]
    assert returns[:, 1].tolist() == [1.5, 3.0, 6.0]


@pytest.mark.parametrize(
    "clone, message",
    [
        ("cooperative", "clone='cooperative'; allowed: {policy: NAME"),
        ("{policy: cooperative, rounds: 0}", "clone.rounds=0; allowed: a number > 0"),
        ("{policy: cooperative, steps: 2.5}", "clone.steps=2.5; allowed: an integer >= 1"),
        ("{policy: cooperative, beta: 1}", r"unknown keys \['beta'\]"),
    ],
)
def test_a_malformed_clone_section_names_what_is_allowed(tmp_path, clone, message):
    recipe = tmp_path / "bad.yml"
    recipe.write_text(CLONE_RECIPE.format(clone=clone))
    with pytest.raises(HyperparamError, match=message):
        load_hyperparams("ppo", "reactive", recipe)


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--init", "hunting_env/training/shipped/ppo_v5"], "both give the first policy"),
        (["--algo", "sac"], "starts a PPO team; this run trains the pursuers with sac"),
    ],
)
def test_a_clone_that_cannot_start_the_run_is_a_one_line_error(tmp_path, capsys, extra, message):
    recipe = tmp_path / "clone.yml"
    recipe.write_text(CLONE_RECIPE.format(clone=CLONE))
    argv = ["--hyperparams", str(recipe), "--scenario", "reactive", "--out", str(tmp_path)]
    assert train_main([*argv, *extra]) == 2
    error = capsys.readouterr().err
    assert message in error and len(error.strip().splitlines()) == 1
    assert not (tmp_path / "reactive").exists()


def test_the_shipped_clone_recipe_clones_the_law_onto_the_stopping_mixture(tmp_path):
    import yaml

    from hunting_env.training.population.selfplay import pursuers_recipe

    recipe = load_hyperparams("ppo", "reactive", "ppo_clone")
    stopping = load_hyperparams("ppo", "reactive", "ppo_stopping")
    assert recipe["clone"]["policy"] == "cooperative_feedforward"
    assert recipe["mixture"] == stopping["mixture"] and "tolerance_curriculum" not in recipe
    # self-play's first round of pursuers clones too
    written = pursuers_recipe("ppo", 3, 3_000_000, tmp_path, source="ppo_clone")
    assert yaml.safe_load(written.read_text())["default"]["clone"] == recipe["clone"]


def test_the_shipped_pool_recipe_is_the_clone_recipe_with_room_for_a_pool_of_sixteen():
    from hunting_env.baselines.registry import Pool, refuse_unplayed_members

    pool_recipe = load_hyperparams("ppo", "reactive", "ppo_clone_pool")
    clone_recipe = load_hyperparams("ppo", "reactive", "ppo_clone")
    assert "prey_mode" not in pool_recipe["mixture"]  # the pool is the prey
    differing = {key for key in clone_recipe if pool_recipe.get(key) != clone_recipe[key]}
    assert differing == {"n_envs", "mixture"}
    stopping_mixture = {k: v for k, v in clone_recipe["mixture"].items() if k != "prey_mode"}
    assert pool_recipe["mixture"] == stopping_mixture
    members = [lambda obs: obs] * 16  # the scripted preys, the shipped one and the exploiters
    refuse_unplayed_members([Pool(members)], pool_recipe["n_envs"])
    with pytest.raises(ValueError, match="members 17-17 would never play"):
        refuse_unplayed_members([Pool([*members, members[0]])], pool_recipe["n_envs"])
