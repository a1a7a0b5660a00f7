"""The environment under other tools: PettingZoo's registry and TorchRL."""

import numpy as np
import pettingzoo
import torch
from torchrl.envs.libs.pettingzoo import PettingZooWrapper
from torchrl.envs.utils import check_env_specs

import hunting_env
from hunting_env import PETTINGZOO_ID, HuntingParallelEnv


def test_pettingzoo_registry_finds_both_forms():
    parallel = pettingzoo.make("parallel", PETTINGZOO_ID, n_pursuers=4)
    assert isinstance(parallel, HuntingParallelEnv) and parallel.config.n_pursuers == 4
    aec = pettingzoo.make("aec", PETTINGZOO_ID, max_cycles=7)
    aec.reset(seed=0)
    steps = 0
    for _agent in aec.agent_iter():
        _, _, terminated, truncated, _ = aec.last()
        aec.step(None if terminated or truncated else np.zeros(2, dtype=np.float32))
        steps += 1
    assert steps == 7 * 3 + 3  # seven rounds of three, then each agent's final no-op step
    assert hunting_env.register_pettingzoo() is True  # idempotent


def make_torchrl_env(**kwargs):
    env = hunting_env.parallel_env(**kwargs)
    return PettingZooWrapper(
        env, return_state=True, group_map={"pursuer": env.possible_agents}, use_mask=False
    )


def test_torchrl_specs_and_grouped_rollout():
    env = make_torchrl_env(max_cycles=30, prey_mode="reactive_noisy")
    check_env_specs(env)
    env.set_seed(0)
    rollout = env.rollout(40, break_when_any_done=False)
    assert rollout["pursuer", "observation"].shape == (40, 3, 12)
    assert rollout["next", "pursuer", "reward"].shape == (40, 3, 1)
    assert rollout["next", "state"].shape == (40, 37)
    assert torch.isfinite(rollout["next", "pursuer", "observation"]).all()
    # the episode is truncated after 30 steps and reset, inside the rollout
    assert rollout["next", "pursuer", "truncated"][29].all()
    assert not rollout["next", "pursuer", "truncated"][30].any()
