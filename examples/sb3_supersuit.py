"""PPO on Hunting-v2 with Stable-Baselines3's defaults, through PettingZoo and SuperSuit.

    python examples/sb3_supersuit.py --agent-steps 5000000 --seed 0 --out runs/examples/sb3_ss

The path PettingZoo documents for SB3: the ``ParallelEnv`` (``hunting_v2.parallel_env()``)
turned into a vector environment with one slot per pursuer
(``supersuit.pettingzoo_env_to_vec_env_v1``), ``--copies`` of it concatenated
(``concat_vec_envs_v1``), all pursuers sharing one ``PPO("MlpPolicy", ...)``. SB3's defaults
but for the rollout's shape, as in ``sb3_vec_env.py`` (docs/train_with_your_library.md).
SuperSuit steps one episode at a time: the same run took about twice as long as through
``HuntingVecEnv``, which steps the copies as one batch. The evaluation is that of
``suite.py``; the run writes ``result.json`` in ``--out``.

SuperSuit's vector environment merges the infos of the reset that starts the next episode over
those of the step that ended the last one, so that an ended episode's ``is_success`` (which SB3's
success rate and the curve read) would always be the new episode's ``False``; ``FinalInfos``
leaves the reset's infos empty, and the ended episode's infos reach SB3 as they were.
"""

from __future__ import annotations

import argparse

import supersuit
from pettingzoo.utils.wrappers import BaseParallelWrapper
from sb3_vec_env import learn_and_report
from stable_baselines3 import PPO
from stable_baselines3.common.utils import set_random_seed

from hunting_env import hunting_v2


class FinalInfos(BaseParallelWrapper):
    """The parallel environment with empty infos at reset, so that SuperSuit's merge of the
    reset's infos over an ended episode's last ones keeps the latter (``is_success`` above)."""

    def reset(self, seed=None, options=None):
        observations, _ = self.env.reset(seed=seed, options=options)
        return observations, {agent: {} for agent in self.env.agents}


def vector_env(scenario: str, copies: int, **config):
    """``copies`` of ``hunting_v2``'s ``scenario`` (with any ``HuntingConfig`` fields) as one
    SB3 vector environment, a slot per pursuer and copy."""
    env = supersuit.pettingzoo_env_to_vec_env_v1(
        FinalInfos(hunting_v2.parallel_env(scenario=scenario, **config))
    )
    return supersuit.concat_vec_envs_v1(env, copies, num_cpus=0, base_class="stable_baselines3")


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="mixed", help="the training task")
    parser.add_argument("--agent-steps", type=int, default=5_000_000)
    parser.add_argument("--copies", type=int, default=64, help="environments concatenated")
    parser.add_argument("--n-steps", type=int, default=256)
    parser.add_argument("--batch-size", type=int, default=1536)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--out", default="runs/examples/sb3_supersuit")
    args = parser.parse_args(argv)

    venv = vector_env(args.scenario, args.copies)
    # SuperSuit's concatenated environment has no seed(), which PPO(seed=...) would call:
    # the seed goes to the policy and the sampling, the episodes draw fresh starts
    set_random_seed(args.seed)
    model = PPO("MlpPolicy", venv, n_steps=args.n_steps, batch_size=args.batch_size)
    return learn_and_report(model, args, path="pettingzoo + supersuit")


if __name__ == "__main__":
    main()
