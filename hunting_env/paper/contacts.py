"""Where the contacts happen: ``infos["collisions"]`` split into obstacles, walls and pursuers.

    python -m hunting_env.paper.contacts --scenario obstacles \\
        --policy cooperative --policy safe_cooperative --episodes 100

plays the same seeded episodes (seeds from 1,000,000, as the evaluation suite's) for the whole
time limit with each policy and prints, per episode, the pursuer-steps in contact with an
obstacle (on an obstacle's rim after the step), a wall (on the arena's edge) and other pursuers
(in contact with neither).
"""

from __future__ import annotations

import numpy as np

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.baselines.memory import start_episodes
from hunting_env.baselines.registry import make_policy
from hunting_env.config.command_line import CommandParser
from hunting_env.core.validation import batch_actions

RIM = 1e-6
"""How close to a rim (m) a pursuer in contact must be to count as touching it."""


def contact_split(cfg: HuntingConfig, policy, episodes: int, seed: int) -> dict[str, float]:
    """Mean pursuer-steps in contact per episode with obstacles, walls and pursuers, over
    ``cfg.max_cycles`` steps of ``episodes`` seeded episodes (capture does not end them)."""
    sim = BatchedHunting(cfg.replace(terminate_on_capture=False), num_envs=episodes, seed=seed)
    obs = sim.reset()
    start_episodes(policy, np.ones(episodes, dtype=bool))
    counts = {"obstacle": 0, "wall": 0, "pursuer": 0}
    for _ in range(cfg.max_cycles):
        out = sim.step(batch_actions(policy(obs), obs.shape[:2] + (2,), "the policy's actions"))
        obs, state = out.obs, sim.state
        touched = out.infos["collisions"].astype(bool)
        dx = state.pursuers[..., 0, None] - state.obstacles[:, None, :, 0]
        dy = state.pursuers[..., 1, None] - state.obstacles[:, None, :, 1]
        rim = np.hypot(dx, dy) - state.obstacles[:, None, :, 2] - cfg.robot_radius
        on_obstacle = (rim < RIM).any(axis=-1)
        room = cfg.arena_half_width - cfg.robot_radius
        on_wall = (cfg.arena_half_width > 0) & (np.abs(state.pursuers[..., :2]) > room - RIM).any(
            -1
        )
        counts["obstacle"] += int((touched & on_obstacle).sum())
        counts["wall"] += int((touched & on_wall & ~on_obstacle).sum())
        counts["pursuer"] += int((touched & ~on_wall & ~on_obstacle).sum())
    return {key: value / episodes for key, value in counts.items()}


def main(argv: list[str] | None = None) -> dict:
    parser = CommandParser(
        "python -m hunting_env.paper.contacts", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--scenario", default="obstacles", help="scenario name")
    parser.add_argument(
        "--policy",
        action="append",
        default=[],
        help="a scripted policy; repeat for several (default: cooperative, safe_cooperative)",
    )
    parser.add_argument("--episodes", type=int, default=100, help="seeded episodes")
    parser.add_argument("--seed", type=int, default=1_000_000, help="first episode seed")
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.seed < 0:
        parser.error("--episodes must be >= 1 and --seed >= 0")
    try:
        cfg = HuntingConfig.from_scenario(args.scenario)
    except ValueError as exc:
        parser.error(str(exc))
    results = {}
    print(f"{args.scenario}: pursuer-steps in contact per episode, over {cfg.max_cycles} steps")
    for name in args.policy or ["cooperative", "safe_cooperative"]:
        results[name] = contact_split(cfg, make_policy(name, cfg), args.episodes, args.seed)
        print(name, ", ".join(f"{key} {value:.2f}" for key, value in results[name].items()))
    return results


if __name__ == "__main__":
    main()
