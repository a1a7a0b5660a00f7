"""A Stable-Baselines3 ``VecEnv`` over the batched core, one slot per pursuer per episode.

``HuntingVecEnv(config, num_episodes=E)`` has ``num_envs = E * n`` slots: slot ``b * n + i`` is
pursuer ``i`` of episode ``b``; ``HuntingVecEnv([config, ...], num_episodes=E)`` trains one policy
over several team sizes or tasks at once. One SB3 policy therefore acts for every pursuer (parameter
sharing) on the pursuer's own observation. The pursuers of an episode end together; the episode
auto-resets, and each of its slots gets, on that step, ``terminal_observation`` (its true last
observation), ``TimeLimit.truncated`` (time-out without capture), ``is_success`` (captured) and
the episode's final errors in its info. The per-step numeric information of every slot is in
:attr:`HuntingVecEnv.last_infos` (arrays), so that the hot path builds no dicts for slots whose
episode goes on.

Seeding follows SB3: ``seed(s)`` takes effect at the next ``reset()``; episode ``b`` is then
seeded ``s + b``, and starts exactly as ``hunting_env.parallel_env(...).reset(seed=s + b)``.

Needs the ``train`` extra (``stable-baselines3``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from hunting_env.batched import BatchedHunting
from hunting_env.config import HuntingConfig, field_names, make_config
from hunting_env.render import EpisodeView
from hunting_env.validation import batch_actions, check_one_layout, check_seed, refuse_agent_prey


class SlotMethods:
    """The ``VecEnv`` methods that address slots alike in every vector env of the package:
    ``env_method`` calls the env's own method once, no slot is wrapped, and indices are
    checked against ``num_envs``."""

    num_envs: int

    def env_method(
        self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs
    ) -> list[Any]:
        """Call a method of this env once, e.g. ``env_method("seed", 3)``; the result is
        returned for every slot asked for."""
        method = getattr(self, method_name, None)
        if method_name.startswith("_") or not callable(method):
            raise AttributeError(f"{type(self).__name__} has no public method {method_name!r}")
        result = method(*method_args, **method_kwargs)
        return [result for _ in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        """No slot is wrapped in a Gymnasium wrapper."""
        return [False for _ in self._indices(indices)]

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, (int, np.integer)):
            chosen = [int(indices)]
        else:
            chosen = [int(k) for k in (indices if isinstance(indices, Iterable) else [indices])]
        bad = [k for k in chosen if not 0 <= k < self.num_envs]
        if bad:
            raise IndexError(
                f"slot indices {bad} are out of range; allowed: 0..{self.num_envs - 1}"
            )
        return chosen


class HuntingVecEnv(SlotMethods, VecEnv):
    """Hunting episodes of one or several configurations as SB3 environment slots.

    With one configuration, ``num_episodes`` episodes give ``num_episodes * n`` slots. With a
    sequence of configurations (say, team sizes 3 to 6 and two prey speeds, as the training
    recipe uses), each gets ``num_episodes`` episodes of its own and the slots of the groups
    follow one another in the order given; every configuration must have the same
    observation size and bounds (``obs_version`` and ``obs_distance_clip``), since one policy
    acts in all of them.

    Args:
        config: the task, a sequence of tasks, or ``None`` for the default (see ``scenario``
            and ``overrides``).
        num_episodes: episodes stepped together, per configuration.
        scenario: a name from ``HuntingConfig.from_scenario`` instead of ``config``.
        render_mode: ``"rgb_array"`` for :meth:`get_images`, or ``None``.
        backend: the simulator path (``BatchedHunting``'s ``backend``).
        prey: ``None`` for the configurations' scripted prey; or a prey that is an agent
            (``prey_mode="agent"`` is then set), steered by a policy: a name of
            ``baselines.prey_policies.PREY_POLICIES``, a ``train --side prey`` run's folder,
            or a callable ``prey_obs (B, d) -> (B, 1)``, called once per step per configuration.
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
        **overrides: Any,
    ) -> None:
        if prey is not None:
            overrides = {**overrides, "prey_mode": "agent"}
        if render_mode not in (None, "rgb_array"):
            raise ValueError(
                f"render_mode={render_mode!r} is invalid; allowed: 'rgb_array' or None"
            )
        if isinstance(config, Sequence) and not isinstance(config, (str, HuntingConfig)):
            if not config:
                raise ValueError("config is an empty sequence; allowed: one or more HuntingConfig")
            configs = [make_config(c, scenario, overrides) for c in config]
        else:
            configs = [make_config(config, scenario, overrides)]
        if prey is None:
            for c in configs:
                refuse_agent_prey(c.prey_mode, "HuntingVecEnv without a prey policy")
            self.preys = None
        else:
            from hunting_env.baselines.prey_policies import prey_policy

            self.preys = [prey_policy(prey, c) for c in configs]
            """The prey's policy in each configuration (``None``: the scripted prey)."""
        self.configs = configs
        self.render_mode = render_mode
        self.sims = [
            BatchedHunting(c, num_envs=num_episodes, autoreset=True, backend=backend)
            for c in configs
        ]
        lows = {s.obs_low.tobytes() for s in self.sims}
        highs = {s.obs_high.tobytes() for s in self.sims}
        if len(lows) > 1 or len(highs) > 1:
            raise ValueError(
                "the configurations have different observation spaces; they must share "
                "obs_version and obs_distance_clip"
            )
        check_one_layout(configs, "HuntingVecEnv")
        self.num_episodes = sum(s.num_envs for s in self.sims)
        self._team_sizes = [c.n_pursuers for c in configs]
        # Slot range [start, stop) and first episode index of each group.
        self._slot_edges = np.cumsum([0] + [s.num_envs * c.n_pursuers for s, c in self._pairs()])
        self._episode_edges = np.cumsum([0] + [s.num_envs for s in self.sims])
        self._slot_group = np.repeat(np.arange(len(configs)), np.diff(self._slot_edges))
        sim = self.sims[0]
        observation_space = spaces.Box(sim.obs_low, sim.obs_high, dtype=np.float32)
        action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
        super().__init__(int(self._slot_edges[-1]), observation_space, action_space)
        self._actions: list[np.ndarray] | None = None
        self._views = [
            [EpisodeView(c, render_mode) for _ in range(s.num_envs)] for s, c in self._pairs()
        ]
        self.last_infos: dict[str, np.ndarray] = {}
        """Per-step information of the last step; with one configuration, the core's arrays
        (``(E, n)`` or ``(E,)``); with several, a list of those, one per configuration."""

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
        local = (slot - int(self._slot_edges[group])) // self._team_sizes[group]
        return int(self._episode_edges[group]) + local

    def reset(self) -> np.ndarray:
        """Start every episode (seeded if ``seed()`` was called); observations ``(slots, d)``."""
        seeded = any(s is not None for s in self._seeds)
        parts = []
        for g, sim in enumerate(self.sims):
            if seeded:
                first, last = self._episode_edges[g], self._episode_edges[g + 1]
                sim.seed(self._episode_seeds[first:last])
            parts.append(sim.reset().reshape(-1, self.observation_space.shape[0]))
            for b, view in enumerate(self._views[g]):
                view.record(sim, b, restart=True)
        self._reset_seeds()
        self._reset_options()
        self._set_last_infos([sim.infos() for sim in self.sims])
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return np.concatenate(parts) if len(parts) > 1 else parts[0].copy()

    def _set_last_infos(self, infos: list[dict[str, np.ndarray]]) -> None:
        self.last_infos = infos[0] if len(infos) == 1 else infos

    def step_async(self, actions: np.ndarray) -> None:
        """Take actions ``(slots, 2)`` for ``step_wait()``; invalid ones raise ``ValueError``."""
        checked = batch_actions(actions, (self.num_envs, 2))
        self._actions = [
            checked[start:stop].reshape(sim.num_envs, c.n_pursuers, 2)
            for (sim, c), start, stop in zip(
                self._pairs(), self._slot_edges[:-1], self._slot_edges[1:]
            )
        ]

    def step_wait(self):
        """Step every episode; auto-reset those that end (SB3's contract)."""
        if self._actions is None:
            raise RuntimeError("step_wait() called without step_async()")
        if self.sim.state is None:
            raise RuntimeError("step() called before reset()")
        actions, self._actions = self._actions, None
        obs_parts, reward_parts, done_parts, infos, step_infos = [], [], [], [], []
        for g, ((sim, cfg), group_actions) in enumerate(zip(self._pairs(), actions)):
            prey = None if self.preys is None else self.preys[g](sim.prey_observations())
            out = sim.step(group_actions, prey_actions=prey)
            n = cfg.n_pursuers
            ended = out.terminated | out.truncated
            group_infos: list[dict[str, Any]] = [{} for _ in range(sim.num_envs * n)]
            for b in np.flatnonzero(ended):
                for i in range(n):
                    group_infos[b * n + i] = {
                        "terminal_observation": out.final_obs[b, i],
                        "TimeLimit.truncated": bool(out.truncated[b]),
                        "is_success": bool(out.final_infos["is_success"][b]),
                        "distance_error": float(out.final_infos["distance_error"][b, i]),
                        "bearing_error": float(out.final_infos["bearing_error"][b, i]),
                        "formation_error": float(out.final_infos["formation_error"][b]),
                        "time": float(out.final_infos["time"][b]),
                        "collisions": int(out.final_infos["collisions"][b, i]),
                    }
            if self.render_mode is not None:
                for b, view in enumerate(self._views[g]):
                    view.record(sim, b, restart=bool(ended[b]))
            obs_parts.append(out.obs.reshape(-1, self.observation_space.shape[0]))
            reward_parts.append(out.rewards.reshape(-1))
            done_parts.append(np.repeat(ended, n))
            infos.extend(group_infos)
            step_infos.append(out.infos)
        self._set_last_infos(step_infos)
        if len(self.sims) == 1:
            # a copy: the caller owns what it is given, the core keeps its own buffer
            obs, rewards, dones = obs_parts[0].copy(), reward_parts[0], done_parts[0]
        else:
            obs = np.concatenate(obs_parts)
            rewards, dones = np.concatenate(reward_parts), np.concatenate(done_parts)
        return obs, rewards.astype(np.float32), dones, infos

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
            n = self._team_sizes[g]
            for b, view in enumerate(self._views[g]):
                frames.extend([view.draw(sim, b)] * n)
        return frames

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attributes of a slot: this env's (``render_mode``, ``num_episodes``), or its
        configuration's (``config``, ``n``, or any config field's value)."""
        slots = self._indices(indices)
        if attr_name in field_names():
            return [getattr(self.configs[self._slot_group[k]], attr_name) for k in slots]
        if attr_name == "config":
            return [self.configs[self._slot_group[k]] for k in slots]
        if attr_name == "n":
            return [self._team_sizes[self._slot_group[k]] for k in slots]
        if attr_name in ("render_mode", "num_episodes"):
            return [getattr(self, attr_name) for _ in slots]
        raise AttributeError(f"HuntingVecEnv slots have no attribute {attr_name!r}")

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set a ``HuntingConfig`` field for every slot (validated). Parameters take effect at
        the next step; ``prey_mode`` at each episode's next reset, since an episode's prey
        behaviour is drawn at its reset (``mixed``), on both backends."""
        if len(self._indices(indices)) != self.num_envs:
            raise ValueError("all slots share one configuration: set_attr needs indices=None")
        if attr_name not in field_names():
            raise AttributeError(f"{attr_name!r} is not a HuntingConfig field")
        changed = [c.replace(**{attr_name: value}) for c in self.configs]
        for old, new in zip(self.configs, changed):
            if (
                new.n_pursuers != old.n_pursuers
                or new.obs_distance_clip != old.obs_distance_clip
                or new.obs_version != old.obs_version
            ):
                raise ValueError(f"set_attr({attr_name!r}) would change the spaces; make a new env")
        for sim, new in zip(self.sims, changed):
            sim.reconfigure(new)
        self.configs = changed
