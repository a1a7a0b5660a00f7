"""The package's PettingZoo environment inside RLlib: how a sampler makes it (``make_env``,
rewards scaled for RLlib's value loss) and how the tolerance curriculum reaches every sampler's
copies (``set_tolerances``). Used by ``rllib_train.py``; needs the ``rllib`` extra."""

from __future__ import annotations

from hunting_env.training.recipes.curriculum import ToleranceCurriculum


def make_env(env_config: dict):
    """The PettingZoo environment as RLlib's ``MultiAgentEnv``, its rewards multiplied by
    ``env_config["reward_scale"]`` (1 by default): RLlib's PPO clips its value loss at
    ``vf_clip_param``, which the unscaled returns (hundreds a step, summed) would saturate."""
    from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv

    import hunting_env

    scale = float(env_config.get("reward_scale", 1.0))

    class ScaledRewards(ParallelPettingZooEnv):
        def step(self, action_dict):
            obs, rewards, terminateds, truncateds, infos = super().step(action_dict)
            return obs, {k: r * scale for k, r in rewards.items()}, terminateds, truncateds, infos

    return ScaledRewards(
        hunting_env.parallel_env(scenario=env_config["scenario"], **env_config.get("overrides", {}))
    )


def hunting_envs(runner) -> list:
    """The package's environments inside one RLlib sampler, below RLlib's wrappers."""
    found = []
    for env in getattr(runner.env, "envs", [runner.env]):
        while not hasattr(env, "par_env"):
            env = env.env
        found.append(env.par_env.unwrapped)
    return found


def set_tolerances(algo, curriculum: ToleranceCurriculum, agent_steps: int) -> None:
    """Every sampler's environments at ``curriculum``'s tolerances for ``agent_steps``: each
    keeps its task's own ``config`` and steps with the scaled one (the evaluation's are not
    touched)."""

    def scale(runner) -> None:
        for env in hunting_envs(runner):
            env.sim.reconfigure(curriculum.configs_at([env.config], agent_steps)[0])

    algo.env_runner_group.foreach_env_runner(scale, local_env_runner=True)


__all__ = ["hunting_envs", "make_env", "set_tolerances"]
