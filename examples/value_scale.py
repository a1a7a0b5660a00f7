"""How far a pursuer's values on Hunting-v2 lie beyond a trainer's value-loss clip.

    python examples/value_scale.py --episodes 64 --gamma 0.99 --clip 10

RLlib's PPO clips its critic's squared error at ``vf_clip_param`` (10 by default), so a sample
whose value is off by more than ``sqrt(10) = 3.2`` gives the critic no gradient; a critic starts
near 0, so its first errors are the returns themselves. This plays ``--episodes`` of
``--scenario`` at version 2 with uniformly random actions in [-1, 1] (about what a freshly
initialised Gaussian policy does once clipped) and prints the magnitudes of each pursuer's
discounted return to go and the share beyond the clip (docs/train_with_your_library.md, "Results").
"""

from __future__ import annotations

import argparse
import json

import numpy as np
from suite import version_2

from hunting_env.core.batched import BatchedHunting
from hunting_env.training.recipes.imitate import discounted_returns


def returns_to_go(scenario: str, episodes: int, gamma: float, seed: int) -> np.ndarray:
    """``(T, B, n)`` discounted returns to go of every pursuer under random actions."""
    cfg = version_2(scenario)
    sim = BatchedHunting(cfg, num_envs=episodes, seed=seed)
    sim.reset()
    rng = np.random.default_rng(seed)
    rewards, ended = [], []
    for _ in range(cfg.max_cycles):
        out = sim.step(rng.uniform(-1.0, 1.0, size=(episodes, cfg.n_pursuers, 2)))
        rewards.append(out.rewards)
        ended.append(out.terminated | out.truncated)
    # an ended episode's successor does not count; nothing follows the last step
    rewards, ended = np.array(rewards), np.array(ended, dtype=float)[..., None]
    return discounted_returns(rewards, ended, np.zeros(rewards.shape[1:]), gamma)


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="reactive")
    parser.add_argument("--episodes", type=int, default=64)
    parser.add_argument("--gamma", type=float, default=0.99)
    parser.add_argument("--clip", type=float, default=10.0, help="the squared-error clip")
    parser.add_argument("--seed", type=int, default=5)
    args = parser.parse_args(argv)
    size = np.abs(returns_to_go(args.scenario, args.episodes, args.gamma, args.seed))
    report = {
        "median": float(np.median(size)),
        "p90": float(np.percentile(size, 90)),
        "beyond_clip": float((size > np.sqrt(args.clip)).mean()),
    }
    print(json.dumps(report))
    return report


if __name__ == "__main__":
    main()
