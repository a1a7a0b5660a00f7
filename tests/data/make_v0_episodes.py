"""Writes v0_episodes.npz: seeded v0 episodes (random actions, and cooperative-law captures)
on both backends. The committed file was made with release 0.1.0, before observation v1 and
``terminate_on_capture`` existed; ``tests/observe/test_observation_v1.py`` checks that v0 still
gives exactly these numbers.

    python tests/data/make_v0_episodes.py tests/data/v0_episodes.npz
"""

import sys

import numpy as np

try:  # this release's import names
    from hunting_env.baselines import POLICIES
except ImportError:  # release 0.1.0's, with which the committed file was made
    from baselines import POLICIES
from hunting_env import BatchedHunting, HuntingConfig

# the reward these episodes were recorded with, version 1's (HuntingConfig's default since 0.4
# is version 2); release 0.1.0 had no such field
V0 = {"reward_version": 1} if "reward_version" in HuntingConfig.__dataclass_fields__ else {}

out = {}
for backend in ("numpy", "numba"):
    for mode in ("mixed", "reactive_noisy"):
        cfg = HuntingConfig(prey_mode=mode, n_pursuers=3, max_cycles=60, **V0)
        sim = BatchedHunting(cfg, num_envs=4, seed=7, backend=backend, autoreset=True)
        obs = [sim.reset().copy()]
        rewards = []
        rng = np.random.default_rng(0)
        for _ in range(80):
            a = rng.uniform(-1, 1, (4, 3, 2))
            o = sim.step(a)
            obs.append(o.obs.copy())
            rewards.append(o.rewards.copy())
        out[f"{backend}_{mode}_obs"] = np.stack(obs)
        out[f"{backend}_{mode}_rewards"] = np.stack(rewards)
for backend in ("numpy", "numba"):
    cfg = HuntingConfig(prey_mode="straight", n_pursuers=3, max_cycles=400, **V0)
    sim = BatchedHunting(cfg, num_envs=2, seed=11, backend=backend, autoreset=True)
    law = POLICIES["cooperative"](cfg)
    o = sim.reset()
    rewards = []
    terms = []
    for _ in range(300):
        s = sim.step(law(o).astype(np.float64))
        o = s.obs
        rewards.append(s.rewards.copy())
        terms.append(s.terminated.copy())
    out[f"{backend}_capture_rewards"] = np.stack(rewards)
    out[f"{backend}_capture_terminated"] = np.stack(terms)
np.savez_compressed(sys.argv[1], **out)
