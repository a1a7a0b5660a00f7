"""A Stable-Baselines3 ``VecEnv`` over the batched core, with the learning side as a parameter.

``HuntingVecEnv(config, num_episodes=E)`` trains the pursuers: it has ``num_envs = E * n``
slots, slot ``b * n + i`` being pursuer ``i`` of episode ``b``, so that one SB3 policy acts for
every pursuer (parameter sharing) on the pursuer's own observation; the prey is the
configuration's scripted one, or a prey policy (``prey=``). ``HuntingVecEnv(config,
num_episodes=E, learner="prey")`` trains the prey (``prey_mode="agent"``, set here): ``E``
slots, one prey per episode, against a pursuer team (``pursuers=``, the cooperative law by
default); the slot sees the prey's observation (``hunting_env.observe.prey_observation``), acts
with its normalised turn rate and receives the prey's zero-sum reward (``reward.prey_reward``).
``PreyVecEnv`` is the second form under its own name.

A sequence of configurations (team sizes, prey speeds) gives each ``E`` episodes of its own,
their slots following one another in the order given. An episode's slots end together; the
episode auto-resets, and each of its slots gets, on that step, ``terminal_observation`` (its
true last observation), ``TimeLimit.truncated`` (time-out without capture) and ``is_success``
in its info: for the pursuers, captured (with the episode's final errors); for the prey,
escaped (the episode ended without a capture; ``captured`` is the team's test). The per-step
numeric information of the pursuers' slots is in :attr:`HuntingVecEnv.last_infos` (arrays),
so that the hot path builds no dicts for slots whose episode goes on.

Seeding follows SB3: ``seed(s)`` takes effect at the next ``reset()``; episode ``b`` is then
seeded ``s + b``, and starts exactly as ``hunting_env.parallel_env(...).reset(seed=s + b)``.

Opponents are policies: a batched callable, a scripted policy's name (``hunting_env.baselines``),
or a list of one callable per configuration; a trained run's folder is loaded above the
environments (``hunting_env.training.runs.resolve``). Needs the ``train`` extra
(``stable-baselines3``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from hunting_env.baselines.memory import start_episodes
from hunting_env.baselines.prey_policies import scripted_prey
from hunting_env.baselines.registry import per_config, refuse_unplayed_members, scripted_team
from hunting_env.config import HuntingConfig, field_names, make_config
from hunting_env.core.batched import BatchedHunting
from hunting_env.core.validation import (
    batch_actions,
    check_one_layout,
    check_reconfiguration,
    check_seed,
    prey_action_shape,
    refuse_agent_prey,
)
from hunting_env.envs.render import EpisodeView
from hunting_env.envs.vec_slots import SlotMethods, final_slot_infos
from hunting_env.model.prey import AGENT
from hunting_env.observe.observation import fit_policy
from hunting_env.observe.prey_observation import prey_observed_by

LEARNERS = ("pursuers", "prey")
"""Who learns through the slots: each pursuer (one slot per pursuer) or the prey (one per
episode)."""


class HuntingVecEnv(SlotMethods, VecEnv):
    """Hunting episodes of one or several configurations as SB3 environment slots.

    Args:
        config: the task, a sequence of tasks, or ``None`` for the default (see ``scenario``
            and ``overrides``). The pursuers' tasks must share the observation's size and
            bounds (one policy acts in all of them); the prey's, the team size.
        num_episodes: episodes stepped together, per configuration.
        scenario: a name from ``HuntingConfig.from_scenario`` instead of ``config``.
        render_mode: ``"rgb_array"`` for :meth:`get_images`, or ``None``.
        backend: the simulator path (``BatchedHunting``'s ``backend``).
        learner: ``"pursuers"`` (the default) or ``"prey"``: who acts through the slots.
        prey: with ``learner="pursuers"``, ``None`` for the configurations' scripted prey; or a
            prey that is an agent (``prey_mode="agent"`` is then set), steered by a policy: a
            name of ``baselines.prey_policies.PREY_POLICIES``, a callable
            ``prey_obs (B, d) -> (B, 1)``, called once per step per configuration, or a list of
            one callable per configuration (a ``train --side prey`` run:
            ``hunting_env.training.runs.resolve.prey_policy``).
        pursuers: with ``learner="prey"``, the team: a batched callable
            ``obs (B, n, d) -> actions (B, n, 2)``, a scripted policy's name or several
            (``baselines.registry.scripted_team``; default ``"cooperative"``), or a list of one
            callable per configuration (a trained team: ``hunting_env.training.runs.resolve``). The
            team observes as it was trained to (``observation.fit_policy``).
        **overrides: ``HuntingConfig`` fields, applied to every configuration.
    """

    def __init__(
        self,
        config: HuntingConfig | Sequence[HuntingConfig] | None = None,
        num_episodes: int = 1,
        scenario: str | None = None,
        render_mode: str | None = None,
        backend: str = "auto",
        prey: Any = None,
        learner: str = "pursuers",
        pursuers: Any = "cooperative",
        **overrides: Any,
    ) -> None:
        if learner not in LEARNERS:
            raise ValueError(f"learner={learner!r} is invalid; allowed: {list(LEARNERS)}")
        if learner == "prey" and prey is not None:
            raise ValueError("learner='prey': the prey learns, so no prey policy is given")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(
                f"render_mode={render_mode!r} is invalid; allowed: 'rgb_array' or None"
            )
        self.learner = learner
        if learner == "prey" or prey is not None:
            overrides = {**overrides, "prey_mode": AGENT}
        many = isinstance(config, Sequence) and not isinstance(config, (str, HuntingConfig))
        if many and not config:
            raise ValueError("config is an empty sequence; allowed: one or more HuntingConfig")
        configs = [make_config(c, scenario, overrides) for c in (config if many else [config])]
        self.preys, self.pursuers = None, None
        """The prey's policy in each configuration (``None``: the scripted prey or the
        learner); the pursuers' (``None``: the learner)."""
        if learner == "prey":
            configs = self._fit_team(configs, pursuers)
        elif prey is None:
            for c in configs:
                refuse_agent_prey(c.prey_mode, "HuntingVecEnv without a prey policy")
        else:
            self.preys = per_config(prey, configs, scripted_prey)
            # a learned prey observes and acts as it was trained to
            configs = [prey_observed_by(p, c) for p, c in zip(self.preys, configs)]
        self.configs = configs
        self.render_mode = render_mode
        self.sims = [
            BatchedHunting(c, num_envs=num_episodes, autoreset=True, backend=backend)
            for c in configs
        ]
        self.num_episodes = sum(s.num_envs for s in self.sims)
        self._slots_per_episode = [c.n_pursuers if learner == "pursuers" else 1 for c in configs]
        # Slot range [start, stop) and first episode index of each group.
        self._slot_edges = np.cumsum(
            [0] + [s.num_envs * k for s, k in zip(self.sims, self._slots_per_episode)]
        )
        self._episode_edges = np.cumsum([0] + [s.num_envs for s in self.sims])
        self._slot_group = np.repeat(np.arange(len(configs)), np.diff(self._slot_edges))
        super().__init__(int(self._slot_edges[-1]), *self._spaces())
        self._actions: list[np.ndarray] | None = None
        self._views = [
            [EpisodeView(c, render_mode) for _ in range(s.num_envs)] for s, c in self._pairs()
        ]
        self.last_infos: dict[str, np.ndarray] = {}
        """Per-step information of the last step; with one configuration, the core's arrays
        (``(E, n)`` or ``(E,)``); with several, a list of those, one per configuration."""

    def _fit_team(self, configs: list[HuntingConfig], pursuers: Any) -> list[HuntingConfig]:
        """The pursuer team of each configuration, fitted to it; returns the tasks as the team
        observes them (a run's observation version and fields, by name)."""
        layouts = {(c.prey_obs_version, c.prey_obs_nearest) for c in configs}
        if len(layouts) > 1 or (
            len({c.n_pursuers for c in configs}) > 1 and configs[0].prey_obs_version == 0
        ):
            raise ValueError(
                "the configurations have different team sizes or prey observation layouts; "
                "the prey's observation version 0 has 2 + 7 n values, so one prey policy "
                "needs one n_pursuers, or prey_obs_version=1 (the same size at every n)"
            )
        teams = [
            fit_policy(team, c)
            for team, c in zip(per_config(pursuers, configs, scripted_team), configs)
        ]
        self.pursuers = [team for _, team in teams]
        return [task for task, _ in teams]

    def _spaces(self) -> tuple[spaces.Box, spaces.Box]:
        """The slots' observation and action spaces, checked to be one for every group."""
        sim = self.sims[0]
        if self.learner == "prey":
            if len({c.prey_action for c in self.configs}) > 1:
                raise ValueError(
                    "the configurations have different prey_action values; one prey policy "
                    "needs one action space"
                )
            low, high = sim.prey_observation_bounds()
            shape = prey_action_shape(self.configs[0].prey_action)
            return spaces.Box(low, high, dtype=np.float32), spaces.Box(-1.0, 1.0, shape, np.float32)
        lows = {s.obs_low.tobytes() for s in self.sims}
        highs = {s.obs_high.tobytes() for s in self.sims}
        if len(lows) > 1 or len(highs) > 1:
            raise ValueError(
                "the configurations have different observation spaces; they must share "
                "obs_version and obs_distance_clip"
            )
        check_one_layout(self.configs, "HuntingVecEnv")
        observation_space = spaces.Box(sim.obs_low, sim.obs_high, dtype=np.float32)
        return observation_space, spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)

    def _pairs(self):
        return zip(self.sims, self.configs)

    @property
    def config(self) -> HuntingConfig:
        """The configuration (the first one, where there are several)."""
        return self.configs[0]

    @property
    def sim(self) -> BatchedHunting:
        """The batched core (the first one, where there are several configurations)."""
        return self.sims[0]

    @property
    def n(self) -> int:
        """Pursuers per episode (of the first configuration, where there are several)."""
        return self.configs[0].n_pursuers

    # --- the VecEnv contract -------------------------------------------------------------------
    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seeds for the next ``reset()``: episode ``b`` (counted over the groups in order)
        gets ``seed + b``; returns the seed of each slot's episode."""
        seed = check_seed(seed)
        if seed is None:
            seed = int(np.random.randint(0, np.iinfo(np.uint32).max, dtype=np.uint32))
        self._episode_seeds = [int(seed) + b for b in range(self.num_episodes)]
        self._seeds = [self._episode_seeds[self._episode_of(slot)] for slot in range(self.num_envs)]
        return self._seeds

    def _episode_of(self, slot: int) -> int:
        group = int(self._slot_group[slot])
        local = (slot - int(self._slot_edges[group])) // self._slots_per_episode[group]
        return int(self._episode_edges[group]) + local

    def reset(self) -> np.ndarray:
        """Start every episode (seeded if ``seed()`` was called); observations ``(slots, d)``."""
        seeded = any(s is not None for s in self._seeds)
        parts = []
        for g, sim in enumerate(self.sims):
            if seeded:
                first, last = self._episode_edges[g], self._episode_edges[g + 1]
                sim.seed(self._episode_seeds[first:last])
            obs = sim.reset()
            self._start_opponents(g, np.ones(sim.num_envs, dtype=bool))
            parts.append(sim.prey_observations() if self.learner == "prey" else self._slots(obs))
            for b, view in enumerate(self._views[g]):
                view.record(sim, b, restart=True)
        self._reset_seeds()
        self._reset_options()
        if self.learner == "pursuers":
            self._set_last_infos([sim.infos() for sim in self.sims])
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return np.concatenate(parts) if len(parts) > 1 else parts[0].copy()

    def _slots(self, obs: np.ndarray) -> np.ndarray:
        return obs.reshape(-1, self.observation_space.shape[0])

    def _set_last_infos(self, infos: list[dict[str, np.ndarray]]) -> None:
        self.last_infos = infos[0] if len(infos) == 1 else infos

    def step_async(self, actions: np.ndarray) -> None:
        """Take actions ``(slots, 2)`` (the prey's: ``(slots, 1)``, or ``(slots, 2)`` with
        ``prey_action="turn_and_speed"``) for ``step_wait()``; invalid ones raise
        ``ValueError``."""
        edges = list(zip(self._slot_edges[:-1], self._slot_edges[1:]))
        if self.learner == "prey":  # one turn rate (and acceleration) per episode
            size = self.action_space.shape[0]
            shape = (self.num_envs,) if size == 1 else (self.num_envs, size)
            checked = batch_actions(actions, shape, "prey actions")
            self._actions = [checked[start:stop] for start, stop in edges]
            return
        checked = batch_actions(actions, (self.num_envs, 2))
        self._actions = [
            checked[start:stop].reshape(sim.num_envs, c.n_pursuers, 2)
            for (sim, c), (start, stop) in zip(self._pairs(), edges)
        ]

    def step_wait(self):
        """Step every episode; auto-reset those that end (SB3's contract)."""
        if self._actions is None:
            raise RuntimeError("step_wait() called without step_async()")
        if self.sim.state is None:
            self._actions = None
            raise RuntimeError("step_wait() called before reset(): call reset() first")
        actions, self._actions = self._actions, None
        obs_parts, reward_parts, done_parts, infos, step_infos = [], [], [], [], []
        for g, ((sim, cfg), own) in enumerate(zip(self._pairs(), actions)):
            if self.learner == "prey":
                team = batch_actions(  # a frozen team's NaN is refused as a learner's is
                    self.pursuers[g](sim.observations()), (sim.num_envs, cfg.n_pursuers, 2),
                    "the pursuer team's actions",
                )  # fmt: skip
                out = sim.step(team, with_infos=False, prey_actions=own)
                obs_parts.append(out.prey_obs)
                reward_parts.append(out.prey_rewards)
            else:
                prey = None if self.preys is None else self.preys[g](sim.prey_observations())
                out = sim.step(own, prey_actions=prey)
                obs_parts.append(self._slots(out.obs))
                reward_parts.append(out.rewards.reshape(-1))
                step_infos.append(out.infos)
            ended = out.terminated | out.truncated
            if ended.any():
                self._start_opponents(g, ended)
            infos.extend(final_slot_infos(out, ended, cfg.n_pursuers, self.learner == "prey"))
            done_parts.append(np.repeat(ended, self._slots_per_episode[g]))
            if self.render_mode is not None:
                for b, view in enumerate(self._views[g]):
                    view.record(sim, b, restart=bool(ended[b]))
        if step_infos:
            self._set_last_infos(step_infos)
        if len(self.sims) == 1:
            # a copy: the caller owns what it is given, the core keeps its own buffer
            obs, rewards, dones = obs_parts[0].copy(), reward_parts[0], done_parts[0]
        else:
            obs = np.concatenate(obs_parts)
            rewards, dones = np.concatenate(reward_parts), np.concatenate(done_parts)
        return obs, rewards.astype(np.float32), dones, infos

    def _start_opponents(self, group: int, starts: np.ndarray) -> None:
        """Tell group ``group``'s opponent with memory which of its episodes start anew."""
        opponents = self.pursuers if self.learner == "prey" else self.preys
        if opponents is not None:
            start_episodes(opponents[group], starts)

    def close(self) -> None:
        """Close the renderers."""
        for views in self._views:
            for view in views:
                view.close()

    def get_images(self) -> Sequence[np.ndarray | None]:
        """One frame per slot (the pursuers of an episode share their episode's frame)."""
        if self.render_mode != "rgb_array":
            return [None] * self.num_envs
        frames = []
        for g, sim in enumerate(self.sims):
            for b, view in enumerate(self._views[g]):
                frames.extend([view.draw(sim, b)] * self._slots_per_episode[g])
        return frames

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attributes of a slot: this env's (``render_mode``, ``num_episodes``, ``learner``),
        or its configuration's (``config``, ``n``, or any config field's value), or
        ``config_index``: the position of its configuration in the list the env was built with
        (the configuration itself may differ from it, fitted to the pursuers' observation)."""
        groups = [self._slot_group[k] for k in self._indices(indices)]
        if attr_name == "config_index":
            return [int(g) for g in groups]
        if attr_name in field_names():
            return [getattr(self.configs[g], attr_name) for g in groups]
        if attr_name == "config":
            return [self.configs[g] for g in groups]
        if attr_name == "n":
            return [self.configs[g].n_pursuers for g in groups]
        if attr_name in ("render_mode", "num_episodes", "learner"):
            return [getattr(self, attr_name) for _ in groups]
        raise AttributeError(f"{type(self).__name__} slots have no attribute {attr_name!r}")

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set a ``HuntingConfig`` field for every slot (validated). Parameters take effect at
        the next step; ``prey_mode`` at each episode's next reset, since an episode's prey
        behaviour is drawn at its reset (``mixed``), on both backends. The spaces stay as they
        are, and so does the prey's being the learner."""
        if len(self._indices(indices)) != self.num_envs:
            raise ValueError("all slots share one configuration: set_attr needs indices=None")
        if attr_name not in field_names():
            raise AttributeError(f"{attr_name!r} is not a HuntingConfig field")
        if self.learner == "prey" and attr_name in ("n_pursuers", "prey_mode"):
            raise AttributeError(f"{attr_name!r} cannot be set where the prey learns")
        changed = [c.replace(**{attr_name: value}) for c in self.configs]
        for old, new in zip(self.configs, changed):
            if (
                new.n_pursuers != old.n_pursuers
                or new.obs_distance_clip != old.obs_distance_clip
                or new.obs_version != old.obs_version
            ):
                raise ValueError(f"set_attr({attr_name!r}) would change the spaces; make a new env")
        for sim, new in zip(self.sims, changed):  # all or nothing: every sim checked first
            check_reconfiguration(sim.cfg, new)
        for sim, new in zip(self.sims, changed):
            sim.reconfigure(new)
        self.configs = changed


class PreyVecEnv(HuntingVecEnv):
    """``HuntingVecEnv(..., learner="prey")``: the prey learns against the team ``pursuers``
    (the cooperative law by default), one slot per episode."""

    def __init__(
        self,
        config: HuntingConfig | Sequence[HuntingConfig] | None = None,
        num_episodes: int = 1,
        pursuers: Any = "cooperative",
        scenario: str | None = None,
        backend: str = "auto",
        render_mode: str | None = None,
        **overrides: Any,
    ) -> None:
        super().__init__(
            config, num_episodes, scenario=scenario, render_mode=render_mode, backend=backend,
            learner="prey", pursuers=pursuers, **overrides,
        )  # fmt: skip
        refuse_unplayed_members(self.pursuers, num_episodes)  # a pool's members all play
