"""A native TorchRL environment over the batched core: ``B`` episodes in one ``EnvBase``.

    >>> from hunting_env.envs.torchrl_env import HuntingTorchRLEnv
    >>> env = HuntingTorchRLEnv(num_envs=4096, n_pursuers=4, prey_mode="mixed", seed=0)
    >>> rollout = env.rollout(100, break_when_any_done=False)   # random actions
    >>> rollout["pursuer", "observation"].shape
    torch.Size([4096, 100, 4, 19])

Unlike TorchRL's ``PettingZooWrapper``, which steps one episode at a time, this steps every
episode of the batch with one call into ``BatchedHunting`` (the compiled kernel where numba is
installed) and moves arrays between numpy and torch without copying where it can.

## Keys (``batch_size = [B]``; ``n`` pursuers, ``d`` the observation size of ``obs_version``)

| key | shape | what |
|---|---|---|
| ``("pursuer", "observation")`` | ``(B, n, d)`` float32 | each pursuer's own observation |
| ``("pursuer", "action")`` | ``(B, n, 2)`` float32 | normalised ``(u_a, u_omega)`` in ``[-1, 1]`` |
| ``("pursuer", "reward")`` | ``(B, n, 1)`` float32 | each pursuer's reward |
| ``("pursuer", "done")`` (and ``terminated``, ``truncated``) | ``(B, n, 1)`` bool | per pursuer |
| ``"done"`` (and ``"terminated"``, ``"truncated"``) | ``(B, 1)`` bool | the episode's flags |
| ``"state"`` | ``(B, n d + 1)`` float32 | the ParallelEnv's ``state()``, for centralised critics |
| ``"is_success"`` | ``(B, 1)`` bool | the prey has been captured in this episode |

With ``prey_mode="agent"`` a ``"prey"`` group of one agent is added: ``("prey", "observation")``
``(B, 1, 2 + 7 n)``, ``("prey", "action")`` ``(B, 1, 1)`` (the normalised turn rate; ``(B, 1,
2)``, acceleration and turn rate, with ``prey_action="turn_and_speed"``),
``("prey", "reward")`` and the prey's done flags, as the ParallelEnv's ``prey_0``.

The pursuers of an episode end together (capture, or ``max_cycles``); terminated means capture.

## Resets and seeding

Resets follow TorchRL: ``reset()`` starts every episode; a ``reset`` whose tensordict has a
``"_reset"`` mask (root or group level, as ``rollout(break_when_any_done=False)`` and the
collectors send it) starts only the masked episodes, the others keeping their state. Seeding
follows the batched core: ``set_seed(s)`` (or ``seed=s``) gives episode slot ``k`` the seed
``s + k`` for every later reset of that slot, so slot ``k``'s first episode is the one
``hunting_env.parallel_env(...).reset(seed=s + k)`` plays.

Needs the ``torchrl`` extra.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from hunting_env.config import HuntingConfig, make_config
from hunting_env.core.batched import BatchedHunting
from hunting_env.core.validation import (
    batch_actions,
    check_one_layout,
    check_reconfiguration,
    check_seed,
)
from hunting_env.model.prey import prey_action_size

PURSUER_GROUP = "pursuer"
PREY_GROUP = "prey"
DONE_KEYS = ("done", "terminated", "truncated")


class HuntingTorchRLEnv(EnvBase):
    """``num_envs`` hunting episodes as one batched TorchRL environment.

    Args:
        config: a ``HuntingConfig``, or a sequence of them (one team size) stepped as one batch,
            ``num_envs`` episodes each; or give ``scenario`` (a name of
            ``HuntingConfig.from_scenario``), and/or config fields as keywords.
        num_envs: episodes per configuration: the batch size ``B`` with one configuration.
        seed: seeds slot ``k`` with ``seed + k`` (``None`` for fresh entropy).
        backend: the batched core's path: ``numpy``, ``numba`` or ``auto``.
        device: where the tensordicts live (the simulation runs on the CPU).
        **overrides: ``HuntingConfig`` fields, e.g. ``n_pursuers=4``.
    """

    batch_locked = True

    def __init__(
        self,
        config: HuntingConfig | Sequence[HuntingConfig] | None = None,
        scenario: str | None = None,
        num_envs: int = 1,
        seed: int | None = None,
        backend: str = "auto",
        device: str | torch.device = "cpu",
        **overrides: Any,
    ) -> None:
        if isinstance(config, Sequence) and not isinstance(config, str):
            if not config or scenario is not None or overrides:
                raise ValueError(
                    "a sequence of configs takes no scenario or overrides, and must not be empty"
                )
            configs = [make_config(cfg, None, {}) for cfg in config]
        else:
            configs = [make_config(config, scenario, overrides)]
        self.configs = configs
        """The configurations, ``num_envs`` episodes each, in the order of the batch."""
        self.config = configs[0]
        self.cores = [BatchedHunting(cfg, num_envs=num_envs, backend=backend) for cfg in configs]
        """One ``BatchedHunting`` per configuration; episode ``b`` of the batch is episode
        ``b % num_envs`` of core ``b // num_envs``."""
        self.core = self.cores[0]
        _check_same_sizes(self.cores)
        super().__init__(batch_size=torch.Size([num_envs * len(configs)]), device=device)
        self.n_pursuers = self.config.n_pursuers
        self.prey_is_agent = self.core.prey_is_agent
        self.group_map = {PURSUER_GROUP: [f"pursuer_{i}" for i in range(self.n_pursuers)]}
        """Group name to agent names, as TorchRL's multi-agent wrappers name them."""
        if self.prey_is_agent:
            self.group_map[PREY_GROUP] = ["prey_0"]
        self._edges = np.arange(len(configs) + 1) * num_envs
        self._make_specs()
        self._set_seed(seed)

    def reconfigure(self, configs: Sequence[HuntingConfig]) -> None:
        """Give each core another configuration of the same sizes
        (``BatchedHunting.reconfigure``), e.g. a curriculum's tolerances."""
        if len(configs) != len(self.cores):
            raise ValueError(f"got {len(configs)} configs for {len(self.cores)} cores")
        check_one_layout([*self.configs, *configs], "HuntingTorchRLEnv", with_state=True)
        for core, cfg in zip(self.cores, configs):  # all or nothing: every core checked first
            check_reconfiguration(core.cfg, cfg)
        for core, cfg in zip(self.cores, configs):
            core.reconfigure(cfg)
        self.configs = list(configs)
        self.config = self.configs[0]

    def _gather(self, method: str) -> np.ndarray:
        """A core method's per-episode arrays over the whole batch, as a new array (the
        core's own are read-only, and a tensor must not alias them)."""
        if len(self.cores) == 1:
            return np.array(getattr(self.core, method)())
        return np.concatenate([getattr(core, method)() for core in self.cores])

    # --- specs ---------------------------------------------------------------------------------
    def _make_specs(self) -> None:
        batch, n, device = self.batch_size, self.n_pursuers, self.device
        low = torch.as_tensor(self.core.obs_low, dtype=torch.float32)
        high = torch.as_tensor(self.core.obs_high, dtype=torch.float32)
        state_low, state_high = (torch.as_tensor(b) for b in self.core.global_state_bounds())
        observation = Composite(
            {
                PURSUER_GROUP: _group(
                    batch,
                    n,
                    observation=Bounded(
                        low.expand(*batch, n, -1), high.expand(*batch, n, -1), device=device
                    ),
                ),
                "state": Bounded(
                    state_low.expand(*batch, -1), state_high.expand(*batch, -1), device=device
                ),
                "is_success": Categorical(2, (*batch, 1), dtype=torch.bool, device=device),
            },
            shape=batch,
        )
        action = Composite(
            {PURSUER_GROUP: _group(batch, n, action=_unit_box(batch, n, 2, device))}, shape=batch
        )
        reward = Composite(
            {PURSUER_GROUP: _group(batch, n, reward=Unbounded((*batch, n, 1), device=device))},
            shape=batch,
        )
        done = Composite(
            {
                **_done_specs((*batch, 1), device),
                PURSUER_GROUP: _group(batch, n, **_done_specs((*batch, n, 1), device)),
            },
            shape=batch,
        )
        if self.prey_is_agent:
            prey_low, prey_high = (torch.as_tensor(b) for b in self.core.prey_observation_bounds())
            observation[PREY_GROUP] = _group(
                batch,
                1,
                observation=Bounded(
                    prey_low.expand(*batch, 1, -1), prey_high.expand(*batch, 1, -1), device=device
                ),
            )
            size = prey_action_size(self.cores[0].cfg.prey_action)
            action[PREY_GROUP] = _group(batch, 1, action=_unit_box(batch, 1, size, device))
            reward[PREY_GROUP] = _group(batch, 1, reward=Unbounded((*batch, 1, 1), device=device))
            done[PREY_GROUP] = _group(batch, 1, **_done_specs((*batch, 1, 1), device))
        self.observation_spec = observation
        self.action_spec = action
        self.reward_spec = reward
        self.done_spec = done

    # --- EnvBase -------------------------------------------------------------------------------
    def _set_seed(self, seed: int | None) -> None:
        """Episode ``b`` of the batch gets the seed ``seed + b`` at its later resets."""
        seed = check_seed(seed)
        for start, core in zip(self._edges, self.cores):
            core.seed(None if seed is None else seed + int(start))

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs: Any) -> TensorDictBase:
        mask = self._reset_mask(tensordict)
        for start, stop, core in zip(self._edges, self._edges[1:], self.cores):
            if mask is None or core.state is None:
                core.reset()
            elif mask[start:stop].any():
                core.reset(np.flatnonzero(mask[start:stop]))
        flags = torch.zeros((*self.batch_size, 1), dtype=torch.bool, device=self.device)
        return self._output(flags, flags, None, None)

    def _reset_mask(self, tensordict: TensorDictBase | None) -> np.ndarray | None:
        """Which episodes a partial reset names (``None``: all), from the root's or the groups'
        ``"_reset"`` entries."""
        if tensordict is None:
            return None
        masks = []
        for key in ("_reset", (PURSUER_GROUP, "_reset"), (PREY_GROUP, "_reset")):
            value = tensordict.get(key, None)
            if value is not None:
                masks.append(value.reshape(self.batch_size[0], -1).any(-1).cpu().numpy())
        if not masks:
            return None
        return np.logical_or.reduce(masks)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        n, num_envs = self.n_pursuers, self.batch_size[0]
        actions = batch_actions(
            tensordict.get((PURSUER_GROUP, "action")).detach().cpu().numpy(),
            (num_envs, n, 2),
            f"('{PURSUER_GROUP}', 'action') (shape (B, n, 2) = {(num_envs, n, 2)})",
        )
        prey_actions = None
        if self.prey_is_agent:
            size = prey_action_size(self.cores[0].cfg.prey_action)
            prey_actions = batch_actions(
                tensordict.get((PREY_GROUP, "action")).detach().cpu().numpy(),
                (num_envs, size),
                f"('{PREY_GROUP}', 'action') (shape (B, 1, {size}) = {(num_envs, 1, size)})",
            )
        outs = [
            core.step(
                actions[start:stop],
                with_infos=False,
                prey_actions=None if prey_actions is None else prey_actions[start:stop],
            )
            for start, stop, core in zip(self._edges, self._edges[1:], self.cores)
        ]
        terminated = torch.from_numpy(_cat([out.terminated for out in outs])).reshape(-1, 1)
        truncated = torch.from_numpy(_cat([out.truncated for out in outs])).reshape(-1, 1)
        rewards = _cat([out.rewards for out in outs])
        prey_rewards = _cat([out.prey_rewards for out in outs]) if self.prey_is_agent else None
        return self._output(terminated, truncated, rewards, prey_rewards)

    def _output(
        self,
        terminated: torch.Tensor,
        truncated: torch.Tensor,
        rewards: np.ndarray | None,
        prey_rewards: np.ndarray | None,
    ) -> TensorDictBase:
        """The tensordict of the current state: observations, state, flags and rewards."""
        batch, n, device = self.batch_size, self.n_pursuers, self.device
        done = terminated | truncated
        flags = {"done": done, "terminated": terminated, "truncated": truncated}
        pursuer = {"observation": torch.from_numpy(self._gather("observations"))}
        pursuer.update({key: value.unsqueeze(1).expand(-1, n, 1) for key, value in flags.items()})
        if rewards is not None:
            pursuer["reward"] = torch.from_numpy(rewards.astype(np.float32)).unsqueeze(-1)
        success = torch.from_numpy(self._gather("episode_success")).reshape(*batch, 1)
        data = {
            **flags,
            PURSUER_GROUP: TensorDict(pursuer, batch_size=(*batch, n)),
            "state": torch.from_numpy(self._gather("global_state")),
            "is_success": success,
        }
        if self.prey_is_agent:
            prey = {"observation": torch.from_numpy(self._gather("prey_observations")).unsqueeze(1)}
            prey.update({key: value.unsqueeze(1) for key, value in flags.items()})
            if prey_rewards is not None:
                prey["reward"] = torch.from_numpy(prey_rewards.astype(np.float32)).reshape(-1, 1, 1)
            data[PREY_GROUP] = TensorDict(prey, batch_size=(*batch, 1))
        return TensorDict(data, batch_size=batch, device=device)


def _cat(arrays: list[np.ndarray]) -> np.ndarray:
    return arrays[0] if len(arrays) == 1 else np.concatenate(arrays)


def _check_same_sizes(cores: list[BatchedHunting]) -> None:
    """One batch needs one team size, observation layout and kind of prey."""
    first = cores[0]
    for core in cores[1:]:
        same = (
            core.cfg.n_pursuers == first.cfg.n_pursuers
            and core.prey_is_agent == first.prey_is_agent
            and core.cfg.prey_action == first.cfg.prey_action
            and np.array_equal(core.obs_low, first.obs_low)
            and np.array_equal(core.obs_high, first.obs_high)
        )
        if not same:
            raise ValueError(
                "every config of one HuntingTorchRLEnv needs the same n_pursuers, obs_version, "
                "obs_distance_clip, prey_action and whether the prey is an agent"
            )
    check_one_layout([core.cfg for core in cores], "HuntingTorchRLEnv", with_state=True)


def _group(batch: torch.Size, agents: int, **specs) -> Composite:
    return Composite(specs, shape=(*batch, agents))


def _unit_box(batch: torch.Size, agents: int, size: int, device) -> Bounded:
    return Bounded(-1.0, 1.0, (*batch, agents, size), dtype=torch.float32, device=device)


def _done_specs(shape: tuple[int, ...], device) -> dict[str, Categorical]:
    """``done``, ``terminated`` and ``truncated`` flags of ``shape``."""
    return {key: Categorical(2, shape, dtype=torch.bool, device=device) for key in DONE_KEYS}


__all__ = ["PREY_GROUP", "PURSUER_GROUP", "HuntingTorchRLEnv"]
