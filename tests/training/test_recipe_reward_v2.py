"""The PPO recipe on reward version 2 (docs/training.md, "The recipe on reward version 2")."""

from hunting_env.training.recipes.hyperparams import load_hyperparams


def test_the_reward_v2_recipe_is_version_5_on_reward_v2_without_its_curriculum():
    """docs/training.md, "The recipe on reward version 2": one change of reward and the
    curriculum left out, every other setting of every section as in ppo.yml."""
    for scenario in ("mixed", "delayed", "ring_comm"):
        v1 = load_hyperparams("ppo", scenario)
        v2 = load_hyperparams("ppo", scenario, "ppo_reward_v2")
        assert v1.pop("tolerance_curriculum") and "tolerance_curriculum" not in v2
        kwargs = dict(v1.pop("env_kwargs"), reward_version=2)
        del kwargs["capture_bonus"]
        assert v2.pop("env_kwargs") == kwargs and v2 == v1, scenario
