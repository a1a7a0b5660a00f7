"""A Stable-Baselines3 ``VecEnv`` for training the prey against a given pursuer team.

``PreyVecEnv(config, num_episodes=E, pursuers="cooperative")`` has ``num_envs = E`` slots, one
prey per episode, with ``prey_mode="agent"`` (set here, whatever the configuration says). The
pursuers are driven by a batched policy: a name of ``hunting_env.baselines.POLICIES`` (the
cooperative law by default), a run folder of a trained pursuer team, or any callable
``obs (B, n, d) -> actions (B, n, 2)``. The slot sees the prey's observation
(``hunting_env.prey_observation``), acts with its normalised turn rate and receives the prey's
zero-sum reward (``reward.prey_reward``). At an episode's end its info has
``terminal_observation``, ``TimeLimit.truncated`` and ``is_success``, which for the prey means
that it escaped: the episode ended without a capture.

Seeding follows SB3 and ``HuntingVecEnv``: ``seed(s)`` takes effect at the next ``reset()``,
and episode ``b`` is then seeded ``s + b``. Needs the ``train`` extra (``stable-baselines3``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from hunting_env.baselines.registry import TeamPolicy, team_policy
from hunting_env.batched import BatchedHunting
from hunting_env.config import HuntingConfig, field_names, make_config
from hunting_env.observation import fit_policy
from hunting_env.prey import AGENT
from hunting_env.validation import batch_actions, check_seed
from hunting_env.vec_env import SlotMethods


class PreyVecEnv(SlotMethods, VecEnv):
    """Episodes of one or several configurations with the prey as the learner, as SB3 slots.

    Args:
        config: the task, a sequence of tasks of one team size (say, several prey speeds), or
            ``None`` for the default (see ``scenario`` and ``overrides``).
        num_episodes: episodes stepped together, per configuration.
        pursuers: the pursuer team (``baselines.registry.team_policy``).
        scenario: a name from ``HuntingConfig.from_scenario`` instead of ``config``.
        backend: the simulator path (``BatchedHunting``'s ``backend``).
        **overrides: ``HuntingConfig`` fields, applied to every configuration.
    """

    def __init__(
        self,
        config: HuntingConfig | Sequence[HuntingConfig] | None = None,
        num_episodes: int = 1,
        pursuers: str | TeamPolicy = "cooperative",
        scenario: str | None = None,
        backend: str = "auto",
        **overrides: Any,
    ) -> None:
        overrides = {**overrides, "prey_mode": AGENT}
        many = isinstance(config, Sequence) and not isinstance(config, (str, HuntingConfig))
        configs = [make_config(c, scenario, overrides) for c in (config if many else [config])]
        if not configs:
            raise ValueError("config is an empty sequence; allowed: one or more HuntingConfig")
        if len({c.n_pursuers for c in configs}) > 1:
            raise ValueError(
                "the configurations have different team sizes; the prey's observation has "
                "2 + 7 n values, so one prey policy needs one n_pursuers"
            )
        # the pursuers' observation is the team's (a run's version and fields, by name)
        teams = [fit_policy(team_policy(pursuers, c), c) for c in configs]
        self.configs = [task for task, _ in teams]
        self.pursuers = [team for _, team in teams]
        self.render_mode = None
        self.sims = [
            BatchedHunting(c, num_envs=num_episodes, autoreset=True, backend=backend)
            for c in self.configs
        ]
        self._edges = np.cumsum([0] + [s.num_envs for s in self.sims])
        low, high = self.sims[0].prey_observation_bounds()
        super().__init__(
            int(self._edges[-1]),
            spaces.Box(low, high, dtype=np.float32),
            spaces.Box(-1.0, 1.0, (1,), dtype=np.float32),
        )
        self._actions: np.ndarray | None = None

    @property
    def config(self) -> HuntingConfig:
        """The configuration (the first one, where there are several)."""
        return self.configs[0]

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seeds for the next ``reset()``: episode ``b`` gets ``seed + b``."""
        seed = check_seed(seed)
        if seed is None:
            seed = int(np.random.randint(0, np.iinfo(np.uint32).max, dtype=np.uint32))
        self._seeds = [seed + b for b in range(self.num_envs)]
        return self._seeds

    def reset(self) -> np.ndarray:
        """Start every episode (seeded if ``seed()`` was called); observations ``(E, d)``."""
        seeded = any(s is not None for s in self._seeds)
        for g, sim in enumerate(self.sims):
            if seeded:
                sim.seed(self._seeds[self._edges[g] : self._edges[g + 1]])
            sim.reset()
        self._reset_seeds()
        self._reset_options()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return np.concatenate([sim.prey_observations() for sim in self.sims])

    def step_async(self, actions: np.ndarray) -> None:
        """Take the prey's actions ``(E, 1)`` for ``step_wait()``; invalid ones raise
        ``ValueError``."""
        self._actions = batch_actions(actions, (self.num_envs,), "prey actions")

    def step_wait(self):
        """Step every episode with the pursuers' policy; auto-reset those that end."""
        if self._actions is None:
            raise RuntimeError("step_wait() called without step_async()")
        if self.sims[0].state is None:
            self._actions = None
            raise RuntimeError("step_wait() called before reset(): call reset() first")
        actions, self._actions = self._actions, None
        obs, rewards, dones, infos = [], [], [], []
        for g, (sim, team) in enumerate(zip(self.sims, self.pursuers)):
            own = actions[self._edges[g] : self._edges[g + 1]]
            out = sim.step(team(sim.observations()), with_infos=False, prey_actions=own)
            ended = out.terminated | out.truncated
            group_infos: list[dict[str, Any]] = [{} for _ in range(sim.num_envs)]
            for b in np.flatnonzero(ended):
                group_infos[b] = {
                    "terminal_observation": out.final_prey_obs[b],
                    "TimeLimit.truncated": bool(out.truncated[b]),
                    "is_success": not bool(out.final_infos["is_success"][b]),
                    "captured": bool(out.final_infos["is_success"][b]),
                    "time": float(out.final_infos["time"][b]),
                }
            obs.append(out.prey_obs)
            rewards.append(out.prey_rewards)
            dones.append(ended)
            infos.extend(group_infos)
        rewards = np.concatenate(rewards).astype(np.float32)
        return np.concatenate(obs), rewards, np.concatenate(dones), infos

    def close(self) -> None:
        """Nothing to close."""

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """A slot's configuration (``config`` or a field's value), or ``render_mode``."""
        slots = self._indices(indices)
        group = np.searchsorted(self._edges, slots, side="right") - 1
        if attr_name == "config":
            return [self.configs[g] for g in group]
        if attr_name in field_names():
            return [getattr(self.configs[g], attr_name) for g in group]
        if attr_name == "render_mode":
            return [None for _ in slots]
        raise AttributeError(f"PreyVecEnv slots have no attribute {attr_name!r}")

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set a ``HuntingConfig`` field for every slot (validated); the team size, the
        observation and the prey's being an agent stay as they are."""
        if len(self._indices(indices)) != self.num_envs:
            raise ValueError("all slots share one configuration: set_attr needs indices=None")
        if attr_name not in field_names() or attr_name in ("n_pursuers", "prey_mode"):
            raise AttributeError(f"{attr_name!r} cannot be set on a PreyVecEnv")
        changed = [c.replace(**{attr_name: value}) for c in self.configs]
        for sim, new in zip(self.sims, changed):
            sim.reconfigure(new)
        self.configs = changed
