"""A long soak of the batched core with auto-resets across random configurations.

    python -m hunting_env.speed.soak                        # >= 10^6 agent-steps
    python -m hunting_env.speed.soak --agent-steps 20000    # what the test suite runs

Every step is checked: observations inside their bounds and finite, rewards and infos finite,
speeds within their limits, headings in (-pi, pi], episode time advancing by one step or restarting
at 0 exactly where an episode ended. Memory (tracemalloc, which sees numpy's buffers) is sampled
after a warm-up and at the end; it must not grow.
"""

from __future__ import annotations

import json
import sys
import time
import tracemalloc

import numpy as np

from hunting_env import PREY_MODES, BatchedHunting, HuntingConfig
from hunting_env.config.command_line import CommandParser


def random_config(rng: np.random.Generator) -> HuntingConfig:
    return HuntingConfig(
        n_pursuers=int(rng.integers(2, 9)),
        dt=float(rng.uniform(0.02, 0.3)),
        max_cycles=int(rng.integers(20, 400)),
        v_min=float(rng.choice([0.0, -5.0])),
        prey_mode=str(rng.choice(PREY_MODES)),
        prey_speed=float(rng.uniform(0.0, 16.0)),
        slot_assignment=str(rng.choice(["fixed", "nearest"])),
        capture_tol_r=float(rng.uniform(0.5, 4.0)),
        capture_tol_beta=float(rng.uniform(0.05, 0.5)),
        reward_sharing=str(rng.choice(["individual", "team"])),
    )


def check(sim: BatchedHunting, out, previous_step: np.ndarray) -> None:
    cfg = sim.cfg
    bad = []
    if (
        not np.isfinite(out.obs).all()
        or (out.obs < sim.obs_low).any()
        or (out.obs > sim.obs_high).any()
    ):
        bad.append("observation outside its space")
    if not np.isfinite(out.rewards).all():
        bad.append("non-finite reward")
    if any(not np.isfinite(v).all() for v in out.infos.values()):
        bad.append("non-finite info")
    speeds = sim.state.pursuers[..., 3]
    if (speeds < cfg.v_min - 1e-9).any() or (speeds > cfg.v_max + 1e-9).any():
        bad.append("speed outside [v_min, v_max]")
    headings = sim.state.bodies[..., 2]
    if (headings <= -np.pi - 1e-12).any() or (headings > np.pi + 1e-12).any():
        bad.append("heading not wrapped")
    ended = out.terminated | out.truncated
    expected = np.where(ended, 0, previous_step + 1)
    if not np.array_equal(sim.state.step, expected):
        bad.append("episode time not monotone")
    if bad:
        raise AssertionError(f"{cfg}: {', '.join(bad)}")


def soak(agent_steps: int, num_envs: int, seed: int, backend: str = "auto") -> dict:
    rng = np.random.default_rng(seed)
    done_steps = episodes = configs = 0
    tracemalloc.start()
    warm_memory = None
    start = time.perf_counter()
    while done_steps < agent_steps:
        cfg = random_config(rng)
        sim = BatchedHunting(
            cfg, num_envs=num_envs, autoreset=True, seed=int(rng.integers(1 << 30)), backend=backend
        )
        sim.reset()
        configs += 1
        for _ in range(2 * cfg.max_cycles):
            previous = sim.state.step.copy()
            actions = rng.uniform(-1.5, 1.5, (num_envs, cfg.n_pursuers, 2))
            out = sim.step(actions)
            check(sim, out, previous)
            episodes += int((out.terminated | out.truncated).sum())
            done_steps += num_envs * cfg.n_pursuers
        if warm_memory is None:
            warm_memory = tracemalloc.get_traced_memory()[0]
    end_memory = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    return {
        "agent_steps": done_steps,
        "episodes_ended": episodes,
        "configurations": configs,
        "seconds": time.perf_counter() - start,
        "memory_after_first_config_mb": warm_memory / 2**20,
        "memory_at_end_mb": end_memory / 2**20,
        "backend": BatchedHunting(HuntingConfig(), backend=backend).backend,
    }


def main(argv: list[str] | None = None) -> int:
    parser = CommandParser("python -m hunting_env.speed.soak", description=__doc__.split("\n")[0])
    parser.add_argument(
        "--agent-steps", type=int, default=1_000_000, help="agent-steps to run at least"
    )
    parser.add_argument("--num-envs", type=int, default=64, help="episodes stepped together")
    parser.add_argument("--seed", type=int, default=0, help="first episode seed")
    parser.add_argument(
        "--backend", default="auto", choices=("auto", "numpy", "numba"), help="simulator path"
    )
    args = parser.parse_args(argv)
    if args.agent_steps < 1 or args.num_envs < 1:
        parser.error("--agent-steps and --num-envs must be >= 1")
    result = soak(args.agent_steps, args.num_envs, args.seed, args.backend)
    print(json.dumps(result, indent=2))
    growth = result["memory_at_end_mb"] - result["memory_after_first_config_mb"]
    if growth > 50:
        print(f"memory grew by {growth:.1f} MB", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
