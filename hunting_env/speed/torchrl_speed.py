"""TorchRL collection speed, for ``hunting-env speed``: the native batched environment
(``hunting_env/envs/torchrl_env.py``) against TorchRL's ``PettingZooWrapper`` of the ParallelEnv, in
the same run, on the one CPU the bench pins, with a random policy (n = 4, reactive prey)."""

from __future__ import annotations

import time
import warnings


def _agent_steps_per_s(run, agent_steps: int, rounds: int) -> float:
    run()  # warm-up: numba's kernel, torch's first calls
    rates = []
    for _ in range(rounds):
        start = time.perf_counter()
        run()
        rates.append(agent_steps / (time.perf_counter() - start))
    return sorted(rates)[len(rates) // 2]


def torchrl_rates(quick: bool) -> dict:
    """Agent-steps/s of random-policy collection: the native env stepped by
    ``step_and_maybe_reset`` and by TorchRL's collector, and the PettingZoo wrapper."""
    try:
        import torch
        from torchrl.envs.libs.pettingzoo import PettingZooWrapper

        from hunting_env.envs.torchrl_env import HuntingTorchRLEnv
    except ImportError:
        return {"native": None}
    try:
        from torchrl.collectors import Collector  # torchrl >= 0.12
    except ImportError:
        from torchrl.collectors import SyncDataCollector as Collector
    from torchrl.envs.utils import RandomPolicy

    import hunting_env

    torch.set_num_threads(1)
    n, batch, steps = 4, 256 if quick else 4096, 5 if quick else 50
    rounds = 1 if quick else 3
    env = HuntingTorchRLEnv(num_envs=batch, n_pursuers=n, prey_mode="reactive", seed=0)
    state = {"td": env.reset()}

    def loop():
        td = state["td"]
        for _ in range(steps):
            _, td = env.step_and_maybe_reset(env.rand_action(td))
        state["td"] = td

    native = _agent_steps_per_s(loop, batch * steps * n, rounds)
    collector = Collector(
        env, RandomPolicy(env.full_action_spec), frames_per_batch=batch * steps, total_frames=-1
    )
    batches = iter(collector)
    collected = _agent_steps_per_s(lambda: next(batches), batch * steps * n, rounds)
    collector.shutdown()

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # TorchRL's remark on the PettingZoo version
        wrapped = PettingZooWrapper(
            hunting_env.parallel_env(n_pursuers=n, prey_mode="reactive", max_cycles=10**7),
            use_mask=False,
            group_map={"pursuer": [f"pursuer_{i}" for i in range(n)]},
        )
    wrapped.set_seed(0)
    wrapped_steps = 20 if quick else 500
    wrapper = _agent_steps_per_s(
        lambda: wrapped.rollout(wrapped_steps, break_when_any_done=False), wrapped_steps * n, rounds
    )
    return {
        "B": batch,
        "n": n,
        "native": native,
        "native_collector": collected,
        "pettingzoo_wrapper": wrapper,
    }


def torchrl_markdown(row: dict) -> list[str]:
    """The bench's lines for :func:`torchrl_rates`."""
    if row.get("native") is None:
        return ["", "TorchRL: not installed (pip install -e '.[torchrl]')"]
    wrapper = row["pettingzoo_wrapper"]
    return [
        "",
        f"| TorchRL, random policy, n={row['n']} | agent-steps/s | × PettingZooWrapper |",
        "|---|---|---|",
        f"| HuntingTorchRLEnv, B={row['B']}, step_and_maybe_reset | {row['native']:,.0f} | "
        f"{row['native'] / wrapper:,.0f}× |",
        f"| HuntingTorchRLEnv, B={row['B']}, TorchRL collector | {row['native_collector']:,.0f} | "
        f"{row['native_collector'] / wrapper:,.0f}× |",
        f"| PettingZooWrapper(ParallelEnv), one episode | {wrapper:,.0f} | 1× |",
    ]


__all__ = ["torchrl_markdown", "torchrl_rates"]
