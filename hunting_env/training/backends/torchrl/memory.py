"""An actor with memory for MAPPO and IPPO (``backends/torchrl/train.py``): a GRU or an LSTM on the
pursuer's own observations, under the MLP head of the memoryless actor
(``backends/torchrl/models.py``).

``policy_kwargs.memory: {cell: gru, hidden_size: 64}`` in a MAPPO or IPPO hyperparameter file
makes the actor recurrent; the critics stay as they are (MAPPO's sees the global ``state``).
The network's state travels in the rollout's TensorDict under ``("pursuer", "memory")`` (the
state before the step, forgotten at an episode's first step) and ``("pursuer",
"next_memory")``; ``is_init`` marks the first step of an episode. Collection runs the network
one step at a time; the loss runs it over sequences of ``memory.sequence_length`` steps of an
episode slot (minibatches of sequences, not of steps), each from the state stored at its first
step, forgetting it where an episode starts inside the sequence. Both go through the same
``torch.nn`` GRU or LSTM, so the log-probabilities of the first epoch are those of the
collection (gradients flow back through a sequence, not past its first step).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.modules import IndependentNormal, ProbabilisticActor

from hunting_env.envs.torchrl_env import PURSUER_GROUP
from hunting_env.training.backends.torchrl.networks import actor_network
from hunting_env.training.runs.episode_memory import EpisodeMemory

OBSERVATION = (PURSUER_GROUP, "observation")
MEMORY = (PURSUER_GROUP, "memory")
NEXT_MEMORY = (PURSUER_GROUP, "next_memory")
IS_INIT = "is_init"


class RecurrentActorNetwork(nn.Module):
    """Observations to the Gaussian's mean and scale through a GRU or LSTM and an MLP head.

    The state of one row is a vector of ``state_size`` values (an LSTM's ``h`` and ``c`` side
    by side), zeros at an episode's start.

    Args:
        obs_size: the observation's size.
        net: ``policy_kwargs`` (``net_arch``, ``activation_fn``, ``log_std_init``, ``memory``).
    """

    def __init__(self, obs_size: int, net: dict[str, Any]) -> None:
        super().__init__()
        memory = net["memory"]
        self.cell = memory["cell"]
        self.hidden_size = int(memory["hidden_size"])
        rnn = nn.GRU if self.cell == "gru" else nn.LSTM
        self.rnn = rnn(obs_size, self.hidden_size, batch_first=True)
        self.head = actor_network(self.hidden_size, net)
        self.state_size = self.hidden_size * (1 if self.cell == "gru" else 2)

    def _to_rnn(self, state: torch.Tensor):
        if self.cell == "gru":
            return state.unsqueeze(0).contiguous()
        h, c = state.split(self.hidden_size, dim=-1)
        return h.unsqueeze(0).contiguous(), c.unsqueeze(0).contiguous()

    def _from_rnn(self, state) -> torch.Tensor:
        if self.cell == "gru":
            return state.squeeze(0)
        return torch.cat([state[0].squeeze(0), state[1].squeeze(0)], dim=-1)

    def run(self, obs: torch.Tensor, state: torch.Tensor, starts: torch.Tensor):
        """Sequences ``obs (R, T, d)`` from ``state (R, S)``; ``starts (R, T)`` bool marks the
        steps that begin an episode (the state is forgotten before them; step 0's state is
        taken as given). Returns ``loc, scale (R, T, 2)`` and the last state ``(R, S)``.

        The GRU runs over the stretches between episode starts in one call each."""
        cuts = [0, *torch.nonzero(starts[:, 1:].any(dim=0)).flatten().add(1).tolist()]
        features = []
        for start, stop in zip(cuts, [*cuts[1:], obs.shape[1]]):
            if start > 0:
                state = state * (~starts[:, start]).unsqueeze(-1)
            out, rnn_state = self.rnn(obs[:, start:stop], self._to_rnn(state))
            state = self._from_rnn(rnn_state)
            features.append(out)
        loc, scale = self.head(torch.cat(features, dim=1))
        return loc, scale, state

    def step(self, obs: torch.Tensor, state: torch.Tensor):
        """One step of rows ``obs (..., d)`` with states ``(..., S)``: ``loc, scale (..., 2)``
        and the states after it."""
        lead = obs.shape[:-1]
        rows = obs.reshape(-1, 1, obs.shape[-1])
        starts = torch.zeros(rows.shape[:2], dtype=torch.bool)
        loc, scale, state = self.run(rows, state.reshape(-1, self.state_size), starts)
        return loc.reshape(*lead, 2), scale.reshape(*lead, 2), state.reshape(*lead, -1)


class RecurrentActorModule(nn.Module):
    """The network as the TensorDict module of the actor: one step per call while collecting;
    over rollouts ``(R, T)`` of ``n`` pursuers each while ``sequences`` is set (the loss)."""

    def __init__(self, network: RecurrentActorNetwork) -> None:
        super().__init__()
        self.network = network
        self.sequences = False

    def forward(self, obs: torch.Tensor, memory: torch.Tensor, is_init: torch.Tensor):
        if not self.sequences:  # obs (B, n, d); memory (B, n, S), already forgotten at starts
            return self.network.step(obs, memory)
        rollouts, steps, n, size = obs.shape
        rows = obs.transpose(1, 2).reshape(rollouts * n, steps, size)
        first = memory[:, 0].reshape(rollouts * n, -1)
        starts = is_init.reshape(rollouts, 1, steps).expand(rollouts, n, steps)
        loc, scale, _ = self.network.run(rows, first, starts.reshape(rollouts * n, steps))

        def per_step(x: torch.Tensor) -> torch.Tensor:
            return x.reshape(rollouts, n, steps, -1).transpose(1, 2)

        return per_step(loc), per_step(scale), memory


def make_recurrent_actor(obs_size: int, net: dict[str, Any]) -> ProbabilisticActor:
    """The shared recurrent actor as a TorchRL module: reads the observation, the memory and
    ``is_init``; writes the action, its log-probability and the next memory."""
    module = TensorDictModule(
        RecurrentActorModule(RecurrentActorNetwork(obs_size, net)),
        in_keys=[OBSERVATION, MEMORY, IS_INIT],
        out_keys=[(PURSUER_GROUP, "loc"), (PURSUER_GROUP, "scale"), NEXT_MEMORY],
    )
    return ProbabilisticActor(
        module,
        in_keys={"loc": (PURSUER_GROUP, "loc"), "scale": (PURSUER_GROUP, "scale")},
        out_keys=[(PURSUER_GROUP, "action")],
        distribution_class=IndependentNormal,
        return_log_prob=True,
    )


class RecurrentActorPolicy:
    """A recurrent actor network as a batched policy with memory: observations ``(B, ..., d)``
    to actions ``(B, ..., 2)`` (the mean, or a sample with a ``generator``), remembering each
    episode's state until :meth:`episodes_started` (``baselines.memory``'s protocol)."""

    def __init__(self, network: RecurrentActorNetwork, generator=None) -> None:
        self.network = network
        self.generator = generator
        self._memory = EpisodeMemory()
        self.episodes_started = self._memory.episodes_started

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        lead = obs.shape[:-1]
        state, starts = self._memory.before(lead)
        size = self.network.state_size
        if state is None:
            state = torch.zeros(*lead, size)
        state = state.reshape(-1, size) * torch.from_numpy(~starts).unsqueeze(-1)
        with torch.no_grad():
            loc, scale, state = self.network.step(
                torch.from_numpy(np.array(obs, dtype=np.float32)).reshape(-1, obs.shape[-1]),
                state,
            )
            if self.generator is not None:
                loc = loc + scale * torch.randn(loc.shape, generator=self.generator)
        self._memory.after(state.reshape(*lead, size))
        return loc.clamp(-1.0, 1.0).reshape(*lead, 2).numpy()


__all__ = [
    "IS_INIT",
    "MEMORY",
    "NEXT_MEMORY",
    "RecurrentActorModule",
    "RecurrentActorNetwork",
    "RecurrentActorPolicy",
    "make_recurrent_actor",
]
