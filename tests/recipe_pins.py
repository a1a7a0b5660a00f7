"""A recipe as the runs shipped before reward versions existed record it (a helper of the
shipped-run tests)."""


def as_recorded(recipe: dict) -> dict:
    """``recipe`` without its ``reward_version: 1``: the shipped runs trained on version 1, the
    only reward there was, and the recipes now pin it so that they train as they did."""
    env_kwargs = dict(recipe["env_kwargs"])
    assert env_kwargs.pop("reward_version") == 1
    return {**recipe, "env_kwargs": env_kwargs}
