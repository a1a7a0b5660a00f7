"""Writes default_episodes.json, the SHA-256 of every array of seeded episodes of the default
configurations on both backends (random actions and the scripted laws: observations of both
versions, rewards, every info, the global state, the end flags). The committed file was made
before obstacles, walls, sensing, communication graphs and mixed teams existed;
``tests/core/test_world_defaults.py`` checks that with all of them off every number is still
exactly these.

    python tests/data/make_default_episodes.py tests/data/default_episodes.json
"""

import hashlib
import json
import sys

import numpy as np

from hunting_env import SCENARIOS, BatchedHunting, HuntingConfig
from hunting_env.baselines import POLICIES

CONFIGS = {
    "mixed_v1": dict(prey_mode="mixed", obs_version=1),
    "six_team": dict(prey_mode="reactive_noisy", n_pursuers=6, reward_sharing="team"),
    "substeps": dict(prey_mode="reactive", substeps=3, v_min=-5.0, terminate_on_capture=False),
    "agent_prey": dict(prey_mode="agent", n_pursuers=4, obs_version=1),
    "paper_b": dict(SCENARIOS["paper_case_b"]),
}

out = {}
for backend in ("numpy", "numba"):
    for name, fields in CONFIGS.items():
        # recorded with reward version 1, HuntingConfig's default before 0.4
        cfg = HuntingConfig(**{**fields, "max_cycles": 90, "reward_version": 1})
        for policy in ("random", "cooperative", "individual", "pure_pursuit"):
            sim = BatchedHunting(cfg, num_envs=5, seed=3, backend=backend, autoreset=True)
            law = POLICIES[policy](cfg)
            obs = sim.reset()
            rng = np.random.default_rng(1)
            rows = {"obs": [obs.copy()], "state": [sim.global_state().copy()]}
            for _ in range(120):
                prey = rng.uniform(-1, 1, 5) if sim.prey_is_agent else None
                step = sim.step(np.asarray(law(obs), dtype=np.float64), prey_actions=prey)
                obs = step.obs
                rows["obs"].append(obs.copy())
                rows["state"].append(sim.global_state().copy())
                rows.setdefault("rewards", []).append(step.rewards.copy())
                rows.setdefault("ends", []).append(np.stack([step.terminated, step.truncated]))
                for key, value in step.infos.items():
                    rows.setdefault(f"info_{key}", []).append(np.asarray(value, dtype=float))
                if step.prey_obs is not None:
                    rows.setdefault("prey_obs", []).append(step.prey_obs.copy())
                    rows.setdefault("prey_rewards", []).append(step.prey_rewards.copy())
            for key, values in rows.items():
                array = np.ascontiguousarray(np.stack(values))
                digest = hashlib.sha256(array.tobytes()).hexdigest()
                out[f"{backend}/{name}/{policy}/{key}"] = digest
with open(sys.argv[1], "w") as file:
    json.dump(out, file, indent=0, sort_keys=True)
