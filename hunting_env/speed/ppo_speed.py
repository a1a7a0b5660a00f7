"""PPO's speed with the recipe, for ``hunting-env speed``: one run with one or two torch
threads, and runs side by side in processes of their own (as ``train --seeds`` runs seeds)."""

from __future__ import annotations

import os
import time

from hunting_env import HuntingConfig


def cores() -> int | None:
    """How many CPUs this process may run on (``None`` where the OS does not say)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return None


def ppo_env_share(timesteps: int, threads: int = 1) -> dict:
    """PPO with the recipe of ``hunting_env/training/recipes/hyperparams/ppo.yml`` (its mixture of
    team sizes and tasks, its normalisation and settings) for ``timesteps`` agent-steps with
    ``threads`` torch threads: agent-steps/s end to end, and the fraction of the time spent in the
    environment."""
    try:
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.vec_env import VecEnvWrapper, VecNormalize

        from hunting_env.envs.vec_env import HuntingVecEnv
        from hunting_env.training.recipes.hyperparams import (
            algo_kwargs_for_sb3,
            load_hyperparams,
            mixture_configs,
            policy_kwargs,
            split,
        )
    except ImportError:
        return {"share": None}

    class Timed(VecEnvWrapper):
        seconds = 0.0

        def reset(self):
            start = time.perf_counter()
            obs = self.venv.reset()
            Timed.seconds += time.perf_counter() - start
            return obs

        def step_wait(self):
            start = time.perf_counter()
            out = self.venv.step_wait()
            Timed.seconds += time.perf_counter() - start
            return out

    torch.set_num_threads(threads)
    run, algo_kwargs = split(load_hyperparams("ppo", "mixed"))
    base = HuntingConfig.from_scenario("mixed", **run["env_kwargs"])
    configs = mixture_configs(base, run["mixture"])
    venv = VecNormalize(Timed(HuntingVecEnv(configs, run["n_envs"])), **run["normalize"])
    model = PPO(
        "MlpPolicy",
        venv,
        seed=0,
        device="cpu",
        policy_kwargs=policy_kwargs(run["policy_kwargs"]),
        **algo_kwargs_for_sb3(algo_kwargs),
    )
    start = time.perf_counter()
    model.learn(total_timesteps=timesteps)
    total = time.perf_counter() - start
    return {
        "share": Timed.seconds / total,
        "agent_steps_per_s": model.num_timesteps / total,
        "timesteps": int(model.num_timesteps),
        "threads": threads,
        "cpus": cores(),
    }


def ppo_side_by_side(timesteps: int, runs: int = 2) -> dict:
    """``runs`` PPO runs at once, one torch thread each, in processes of their own (as
    ``hunting_env.training.train --seeds`` runs seeds): each run's rate and their sum."""
    import multiprocessing

    with multiprocessing.get_context("spawn").Pool(runs) as pool:
        results = pool.starmap(ppo_env_share, [(timesteps, 1)] * runs)
    if any(r["share"] is None for r in results):
        return {"total": None}
    rates = [r["agent_steps_per_s"] for r in results]
    return {
        "per_run": rates,
        "total": sum(rates),
        "timesteps": results[0]["timesteps"],
        "cpus": results[0]["cpus"],
    }
