"""PPO on Hunting-v2 with Stable-Baselines3's defaults, through ``HuntingVecEnv``.

    python examples/sb3_vec_env.py --agent-steps 5000000 --seed 0 --out runs/examples/sb3

``HuntingVecEnv`` is the batched core as an SB3 ``VecEnv``: one slot per pursuer of ``--episodes``
episodes, all pursuers sharing one policy. PPO is ``PPO("MlpPolicy", venv)`` with SB3's defaults but
for the rollout's shape, which fits the budget to this machine (docs/train_with_your_library.md):
``n_steps`` 256 per slot and minibatches of 1,536 (SB3: 2,048 and 64, which with 192 slots would
make 6,000 gradient steps a rollout). The run writes ``result.json`` (capture rates on unseen
episodes, ``suite.py``, agent-steps, wall-clock, the learning curve) in ``--out``, and the
trained model as a run the package plays (``model.zip``, ``run.json`` and the identity
``vecnormalize.pkl`` its loader reads: ``hunting-env benchmark --learned NAME=FOLDER``).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from suite import capture_rates, version_2

from hunting_env.envs.vec_env import HuntingVecEnv
from hunting_env.training.runs.record import playable_record


class Curve(BaseCallback):
    """After each rollout: the agent-steps, the wall-clock and the rollout's capture rate."""

    def __init__(self) -> None:
        super().__init__()
        self.started, self.points, self.ends, self.captures = time.perf_counter(), [], 0, 0

    def _on_step(self) -> bool:
        dones = self.locals["dones"]
        self.ends += int(dones.sum())
        # an ended slot's info says whether its episode was a capture (SB3's is_success)
        infos = self.locals["infos"]
        self.captures += sum(bool(info.get("is_success")) for info, d in zip(infos, dones) if d)
        return True

    def _on_rollout_end(self) -> None:
        rate = self.captures / self.ends if self.ends else None
        self.points.append(
            {"agent_steps": self.num_timesteps, "seconds": time.perf_counter() - self.started,
             "capture_rate": rate}
        )  # fmt: skip
        self.ends = self.captures = 0


def write_run(model, args, out: Path) -> None:
    """``model.zip`` with the record and statistics that ``hunting_env.training.runs.policy``
    reads: the configuration it trained on (``version_2(args.scenario)``: the observation is the
    same through SuperSuit) and a ``VecNormalize`` that normalises nothing, as trained."""
    from stable_baselines3.common.vec_env import VecNormalize

    cfg = version_2(args.scenario)
    model.save(out / "model.zip")
    identity = VecNormalize(HuntingVecEnv(cfg, num_episodes=1), norm_obs=False, norm_reward=False)
    identity.save(str(out / "vecnormalize.pkl"))  # pickled without its environment
    record = {
        "library": "stable-baselines3",
        **playable_record(cfg, "ppo", args.seed, args.scenario, "sb3"),
    }
    (out / "run.json").write_text(json.dumps(record, indent=2, default=list))


def learn_and_report(model, args, path: str) -> dict:
    """Train ``model`` for ``--agent-steps``, then write its ``model.zip`` and ``result.json``
    (the suite's capture rates of its deterministic actions) in ``--out``."""
    curve = Curve()
    started = time.perf_counter()
    model.learn(total_timesteps=args.agent_steps, callback=curve)
    seconds = time.perf_counter() - started

    def predict(obs: np.ndarray) -> np.ndarray:
        actions, _ = model.predict(obs.reshape(-1, obs.shape[-1]), deterministic=True)
        return actions.reshape(*obs.shape[:-1], -1)

    result = {
        "library": "stable-baselines3",
        "path": path,
        "args": vars(args),
        "agent_steps": model.num_timesteps,
        "seconds": seconds,
        "curve": curve.points,
        "capture": capture_rates(predict, args.eval_episodes),
    }
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write_run(model, args, out)
    (out / "result.json").write_text(json.dumps(result, indent=2))
    print(json.dumps(result["capture"]))
    return result


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="mixed", help="the training task")
    parser.add_argument("--agent-steps", type=int, default=5_000_000)
    parser.add_argument("--episodes", type=int, default=64, help="episodes stepped at once")
    parser.add_argument("--n-steps", type=int, default=256)
    parser.add_argument("--batch-size", type=int, default=1536)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--out", default="runs/examples/sb3")
    args = parser.parse_args(argv)

    venv = HuntingVecEnv(version_2(args.scenario), num_episodes=args.episodes)
    venv.seed(args.seed)
    model = PPO("MlpPolicy", venv, n_steps=args.n_steps, batch_size=args.batch_size, seed=args.seed)
    return learn_and_report(model, args, path="HuntingVecEnv")


if __name__ == "__main__":
    main()
