"""MAPPO on Hunting-v2 with TorchRL, written as TorchRL's multi-agent PPO tutorial writes it.

    python examples/torchrl_mappo.py --agent-steps 5000000 --seed 0 --out runs/examples/torchrl

The tutorial ("Multi-Agent Reinforcement Learning (PPO) with TorchRL", VMAS's navigation task)
with the hunting environment in VMAS's place. Its algorithm is kept as it is: one
``MultiAgentMLP`` policy shared by the pursuers (two layers of 256, tanh) into a ``TanhNormal``,
a centralised ``MultiAgentMLP`` critic (``--ippo``: each pursuer's own observation), the stock
``ClipPPOLoss`` (clip 0.2, entropy bonus 1e-4, advantages not normalised), GAE (gamma 0.99,
lambda 0.9), Adam at 3e-4, gradients clipped at 1, 30 epochs of minibatches of 400 frames over
batches of 6,000 frames. What is changed is only what fits the run to its budget and to this
environment (docs/train_with_your_library.md): ``--agent-steps`` instead of the tutorial's ten
batches; the batch shapes (below: 60,000 frames, 10 epochs of minibatches of 6,000; the
tutorial's are ``--frames-per-batch 6000 --epochs 30 --minibatch-size 400``); its batch's
environments from ``frames_per_batch // max_steps`` (500 steps here, not VMAS's 100); and the
evaluation at the end.

A frame is one step of one episode, ``n_pursuers`` agent-steps. The run writes ``result.json``
(capture rates on unseen episodes, ``suite.py``; agent-steps, wall-clock, the curve of training
returns) in ``--out``, and the shared actor as a run the package plays (``model.pt`` and
``run.json``, the format of BenchMARL's and RLlib's exported actors), which
``hunting-env benchmark --learned NAME=FOLDER`` plays.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch
from suite import capture_rates
from tensordict import TensorDict
from tensordict.nn import TensorDictModule
from tensordict.nn.distributions import NormalParamExtractor
from torch import nn
from torchrl.data.replay_buffers import ReplayBuffer
from torchrl.data.replay_buffers.samplers import SamplerWithoutReplacement
from torchrl.data.replay_buffers.storages import LazyTensorStorage
from torchrl.envs.utils import ExplorationType, set_exploration_type
from torchrl.modules import MultiAgentMLP, ProbabilisticActor, TanhNormal
from torchrl.objectives import ClipPPOLoss, ValueEstimators

from hunting_env.envs.torchrl_env import HuntingTorchRLEnv
from hunting_env.training.runs.record import playable_record
from hunting_env.training.runs.weights import shared_mlp_actor

try:  # TorchRL 0.15 renamed the tutorial's collector
    from torchrl.collectors import Collector as SyncDataCollector
except ImportError:
    from torchrl.collectors import SyncDataCollector

# The tutorial's batch shapes: 6,000 frames a batch, 30 epochs of minibatches of 400 (450
# gradient steps a batch), about 40 s per 18,000 agent-steps on one core of a 2-core machine,
# three hours for 5 M. Fitted to the budget (the same samples per gradient step as the
# tutorial's, 15 x fewer gradient steps): 60,000 frames, 10 epochs of 6,000.
FRAMES_PER_BATCH = 60_000
NUM_EPOCHS = 10
MINIBATCH_SIZE = 6_000
LR = 3e-4
MAX_GRAD_NORM = 1.0
CLIP_EPSILON = 0.2
GAMMA = 0.99
LMBDA = 0.9
ENTROPY_EPS = 1e-4
GROUP = "pursuer"  # the tutorial's "agents"


def make_env(scenario: str, num_envs: int, seed: int) -> HuntingTorchRLEnv:
    """``num_envs`` episodes of ``scenario`` at version 2 (``obs_version=1``, reward 2)."""
    return HuntingTorchRLEnv(
        scenario=scenario, num_envs=num_envs, seed=seed, obs_version=1, reward_version=2
    )


def make_policy(env: HuntingTorchRLEnv) -> ProbabilisticActor:
    n = env.config.n_pursuers
    obs_size = env.observation_spec[GROUP, "observation"].shape[-1]
    action_spec = env.full_action_spec[GROUP, "action"]
    network = nn.Sequential(
        MultiAgentMLP(
            n_agent_inputs=obs_size,
            n_agent_outputs=2 * action_spec.shape[-1],
            n_agents=n,
            centralised=False,
            share_params=True,
            depth=2,
            num_cells=256,
            activation_class=nn.Tanh,
        ),
        NormalParamExtractor(),
    )
    module = TensorDictModule(
        network, in_keys=[(GROUP, "observation")], out_keys=[(GROUP, "loc"), (GROUP, "scale")]
    )
    return ProbabilisticActor(
        module=module,
        spec=env.full_action_spec[GROUP, "action"],
        in_keys=[(GROUP, "loc"), (GROUP, "scale")],
        out_keys=[(GROUP, "action")],
        distribution_class=TanhNormal,
        distribution_kwargs={"low": action_spec.space.low, "high": action_spec.space.high},
        return_log_prob=True,
    )


def make_critic(env: HuntingTorchRLEnv, centralised: bool) -> TensorDictModule:
    obs_size = env.observation_spec[GROUP, "observation"].shape[-1]
    network = MultiAgentMLP(
        n_agent_inputs=obs_size,
        n_agent_outputs=1,
        n_agents=env.config.n_pursuers,
        centralised=centralised,
        share_params=True,
        depth=2,
        num_cells=256,
        activation_class=nn.Tanh,
    )
    return TensorDictModule(
        network, in_keys=[(GROUP, "observation")], out_keys=[(GROUP, "state_value")]
    )


def deterministic(policy):
    """The policy's deterministic actions as a batched policy of numpy observations."""

    def predict(obs: np.ndarray) -> np.ndarray:
        observation = torch.as_tensor(np.array(obs, dtype=np.float32))
        td = TensorDict({GROUP: {"observation": observation}}, batch_size=obs.shape[:1])
        with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
            return policy(td)[GROUP, "action"].numpy()

    return predict


def write_actor(policy, env: HuntingTorchRLEnv, args: argparse.Namespace, out: Path) -> None:
    """The shared actor as a run folder in ``out`` that the package plays
    (``hunting_env/training/backends/benchmarl/policy.py``): ``model.pt``, checked against
    ``deterministic(policy)`` (the tanh of the ``TanhNormal``'s location), and ``run.json``."""
    obs_size = env.observation_spec[GROUP, "observation"].shape[-1]
    mlp = next(m for m in policy.modules() if isinstance(m, MultiAgentMLP))
    network = {"num_cells": [256, 256], "activation": "tanh", "squash": "tanh"}
    actor = shared_mlp_actor(mlp, obs_size, network)
    obs = torch.randn(16, env.config.n_pursuers, obs_size)
    with torch.no_grad():
        copied = torch.tanh(actor(obs)[..., :2]).numpy()
    if not np.allclose(copied, deterministic(policy)(obs.numpy()), atol=1e-5):
        raise ValueError("the exported actor does not reproduce the policy")
    torch.save({"actor": actor.state_dict()}, out / "model.pt")
    algo = "ippo" if args.ippo else "mappo"
    record = {
        "library": "torchrl",
        "algo": algo,
        "seed": args.seed,
        **playable_record(env.config, algo, args.seed, args.scenario, "torchrl_tutorial"),
        "network": network,
    }
    (out / "run.json").write_text(json.dumps(record, indent=2, default=str))


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="mixed", help="the training task")
    parser.add_argument("--agent-steps", type=int, default=5_000_000, help="training budget")
    parser.add_argument("--frames-per-batch", type=int, default=FRAMES_PER_BATCH)
    parser.add_argument("--minibatch-size", type=int, default=MINIBATCH_SIZE)
    parser.add_argument("--epochs", type=int, default=NUM_EPOCHS)
    parser.add_argument("--ippo", action="store_true", help="a decentralised critic (IPPO)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-episodes", type=int, default=100)
    parser.add_argument("--out", default="runs/examples/torchrl")
    args = parser.parse_args(argv)
    torch.manual_seed(args.seed)

    probe = make_env(args.scenario, 1, args.seed)
    n, max_steps = probe.config.n_pursuers, probe.config.max_cycles
    num_envs = max(1, args.frames_per_batch // max_steps)  # the tutorial's num_vmas_envs
    frames_per_batch = num_envs * max_steps
    env = make_env(args.scenario, num_envs, args.seed)
    policy = make_policy(env)
    critic = make_critic(env, centralised=not args.ippo)
    total_frames = -(-args.agent_steps // n // frames_per_batch) * frames_per_batch
    collector = SyncDataCollector(
        env, policy, frames_per_batch=frames_per_batch, total_frames=total_frames
    )
    buffer = ReplayBuffer(
        storage=LazyTensorStorage(frames_per_batch),
        sampler=SamplerWithoutReplacement(),
        batch_size=min(args.minibatch_size, frames_per_batch),
    )
    loss_module = ClipPPOLoss(
        actor_network=policy,
        critic_network=critic,
        clip_epsilon=CLIP_EPSILON,
        entropy_coeff=ENTROPY_EPS,
        normalize_advantage=False,  # the tutorial's: advantages are not normalised
    )
    loss_module.set_keys(
        reward=(GROUP, "reward"),
        action=(GROUP, "action"),
        value=(GROUP, "state_value"),
        done=(GROUP, "done"),
        terminated=(GROUP, "terminated"),
    )
    loss_module.make_value_estimator(ValueEstimators.GAE, gamma=GAMMA, lmbda=LMBDA)
    optimiser = torch.optim.Adam(loss_module.parameters(), LR)

    started, curve, frames = time.perf_counter(), [], 0
    for data in collector:
        with torch.no_grad():
            loss_module.value_estimator(
                data, params=loss_module.critic_network_params, target_params=None
            )
        buffer.extend(data.reshape(-1))
        for _ in range(args.epochs):
            for _ in range(max(1, frames_per_batch // args.minibatch_size)):
                losses = loss_module(buffer.sample())
                total = losses["loss_objective"] + losses["loss_critic"] + losses["loss_entropy"]
                total.backward()
                torch.nn.utils.clip_grad_norm_(loss_module.parameters(), MAX_GRAD_NORM)
                optimiser.step()
                optimiser.zero_grad()
        collector.update_policy_weights_()
        frames += frames_per_batch
        done = data["next", "done"].squeeze(-1)
        reward = data["next", GROUP, "reward"].mean(dim=(-2, -1))
        curve.append(
            {
                "agent_steps": frames * n,
                "seconds": time.perf_counter() - started,
                "mean_step_reward": float(reward.mean()),
                "capture_rate": float(data["next", "terminated"].squeeze(-1)[done].float().mean())
                if done.any()
                else None,
            }
        )
        print(json.dumps(curve[-1]))
    collector.shutdown()
    result = {
        "library": "torchrl",
        "algorithm": "ippo" if args.ippo else "mappo",
        "args": vars(args),
        "agent_steps": frames * n,
        "seconds": time.perf_counter() - started,
        "curve": curve,
        "capture": capture_rates(deterministic(policy), args.eval_episodes),
    }
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "result.json").write_text(json.dumps(result, indent=2, default=str))
    write_actor(policy, env, args, out)
    print(json.dumps(result["capture"]))
    return result


if __name__ == "__main__":
    np.set_printoptions(precision=3)
    main()
