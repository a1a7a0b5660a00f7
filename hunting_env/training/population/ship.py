"""Copy a training run into ``hunting_env/training/shipped/`` with recorded actions for its test.

    python -m hunting_env.training.population.ship runs/train/mixed/ppo_s3 --out
    hunting_env/training/shipped/ppo_v5

The folder gets the run's ``model.zip``, ``vecnormalize.pkl`` and ``run.json``, and
``recorded_actions.npz``: the observations of a seeded episode of the run's observation version
(``reactive`` prey, three pursuers, every 25th step of the first 200) and the actions the policy
took on them, which the tests replay. For a prey's run (``train --side prey``) the episode is
the same with the prey as the agent ``prey_0`` and the cooperative law for the pursuers, in the
prey run's own scenario (whose world it observes), and the observations are the prey's.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import numpy as np

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines import CooperativeLyapunovPolicy
from hunting_env.baselines.memory import has_memory, start_episodes
from hunting_env.config.command_line import CommandParser
from hunting_env.observe.prey_observation import prey_observed_by
from hunting_env.training.runs.policy import LearnedPolicy

RECORD_SEED = 1_000_000
RECORD_STEPS = range(0, 200, 25)


def record_actions(policy: LearnedPolicy) -> dict[str, np.ndarray]:
    """Observations ``(8, 3, d)`` of a seeded episode and the policy's actions on them (the
    prey's ``(8, d)``, for a prey's run). A policy with memory (``baselines.memory``) is
    recorded at every step up to the last of those, ``(176, 3, d)``, with the actions it took
    as it played them in order: what :func:`replay` gives back."""
    prey = policy.side == "prey"
    memory = has_memory(policy)
    steps = range(max(RECORD_STEPS) + 1) if memory else RECORD_STEPS
    settings = getattr(policy, "observation_settings", {"obs_version": policy.obs_version})
    # a prey is recorded in its own run's scenario, whose world (walls, obstacles) it observes
    scenario = policy.record["args"].get("scenario", "reactive") if prey else "reactive"
    cfg = HuntingConfig.from_scenario(
        scenario, **settings, prey_mode="agent" if prey else "reactive"
    )
    if prey:  # a prey observes and acts as it trained (its observation version, its action)
        cfg = prey_observed_by(policy, cfg)
    sim = BatchedHunting(cfg, num_envs=1, seed=RECORD_SEED, backend="numpy")
    obs = sim.reset()
    start_episodes(policy, np.ones(1, dtype=bool))
    team = CooperativeLyapunovPolicy(cfg) if prey else policy
    observations, taken = [], []
    for step in range(max(RECORD_STEPS) + 1):
        seen = sim.prey_observations() if prey else obs
        own = policy(seen)
        if step in steps:
            observations.append(seen[0].copy())
            taken.append(own[0].copy())
        obs = sim.step(team(obs) if prey else own, prey_actions=own if prey else None).obs
    observations = np.stack(observations)
    actions = np.stack(taken) if memory else policy(observations)
    return {"observations": observations, "actions": actions}


def replay(policy, observations: np.ndarray) -> np.ndarray:
    """The actions ``policy`` takes on recorded ``observations``: all at once for a policy
    without memory; one step after another from an episode's start for one with memory."""
    if not has_memory(policy):
        return policy(observations)
    start_episodes(policy, np.ones(1, dtype=bool))
    return np.stack([policy(seen[None])[0] for seen in observations])


def ship(run: Path, out: Path) -> Path:
    """Copy ``run`` to ``out`` and record its actions; returns ``out``."""
    policy = LearnedPolicy(run)  # refuses a damaged folder before anything is copied
    out.mkdir(parents=True, exist_ok=True)
    for name in ("model.zip", "vecnormalize.pkl", "run.json"):
        shutil.copy2(run / name, out / name)
    np.savez(out / "recorded_actions.npz", **record_actions(LearnedPolicy(out)))
    print(f"shipped {run} to {out} (observation version {policy.obs_version})")
    return out


def main(argv: list[str] | None = None) -> int:
    """Command line: ship one run."""
    parser = CommandParser(
        "python -m hunting_env.training.population.ship", description=__doc__.split("\n")[0]
    )
    parser.add_argument("run", help="a training-run folder")
    parser.add_argument("--out", required=True, help="the shipped folder to write")
    args = parser.parse_args(argv)
    ship(Path(args.run), Path(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
