"""A Stable-Baselines3 ``VecEnv`` over the batched core, one slot per pursuer per episode.

``HuntingVecEnv(config, num_episodes=E)`` has ``num_envs = E * n`` slots: slot ``b * n + i`` is
pursuer ``i`` of episode ``b``. One SB3 policy therefore acts for every pursuer (parameter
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
from hunting_env.config import HuntingConfig, field_names
from hunting_env.parallel_env import make_config
from hunting_env.render import EpisodeView
from hunting_env.validation import batch_actions


class HuntingVecEnv(VecEnv):
    """``num_episodes`` hunting episodes as ``num_episodes * n`` SB3 environment slots.

    Args:
        config: the task, or ``None`` for the default (see ``scenario`` and ``overrides``).
        num_episodes: episodes stepped together.
        scenario: a name from ``HuntingConfig.from_scenario`` instead of ``config``.
        render_mode: ``"rgb_array"`` for :meth:`get_images`, or ``None``.
        backend: the simulator path (``BatchedHunting``'s ``backend``).
        **overrides: ``HuntingConfig`` fields.
    """

    def __init__(
        self,
        config: HuntingConfig | None = None,
        num_episodes: int = 1,
        scenario: str | None = None,
        render_mode: str | None = None,
        backend: str = "auto",
        **overrides: Any,
    ) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(
                f"render_mode={render_mode!r} is invalid; allowed: 'rgb_array' or None"
            )
        self.config = make_config(config, scenario, overrides)
        self.render_mode = render_mode
        self.sim = BatchedHunting(
            self.config, num_envs=num_episodes, autoreset=True, backend=backend
        )
        self.num_episodes = self.sim.num_envs
        self.n = self.config.n_pursuers
        observation_space = spaces.Box(self.sim.obs_low, self.sim.obs_high, dtype=np.float32)
        action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
        super().__init__(self.num_episodes * self.n, observation_space, action_space)
        self._actions: np.ndarray | None = None
        self._views = [EpisodeView(self.config, render_mode) for _ in range(self.num_episodes)]
        self.last_infos: dict[str, np.ndarray] = {}

    # --- the VecEnv contract -------------------------------------------------------------------
    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seeds for the next ``reset()``: episode ``b`` gets ``seed + b``."""
        if seed is None:
            seed = int(np.random.randint(0, np.iinfo(np.uint32).max, dtype=np.uint32))
        self._seeds = [int(seed) + slot // self.n for slot in range(self.num_envs)]
        return self._seeds

    def reset(self) -> np.ndarray:
        """Start every episode (seeded if ``seed()`` was called); observations ``(E n, 12)``."""
        if any(s is not None for s in self._seeds):
            self.sim.seed([self._seeds[b * self.n] for b in range(self.num_episodes)])
        self._reset_seeds()
        self._reset_options()
        obs = self.sim.reset()
        self.last_infos = self.sim.infos()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        for b, view in enumerate(self._views):
            view.record(_Slot(self.sim, b), restart=True)
        return obs.reshape(self.num_envs, -1)

    def step_async(self, actions: np.ndarray) -> None:
        """Take actions ``(E n, 2)`` for ``step_wait()``; invalid ones raise ``ValueError``."""
        self._actions = batch_actions(actions, (self.num_episodes, self.n, 2))

    def step_wait(self):
        """Step every episode; auto-reset those that end (SB3's contract)."""
        if self._actions is None:
            raise RuntimeError("step_wait() called without step_async()")
        if self.sim.state is None:
            raise RuntimeError("step() called before reset()")
        out = self.sim.step(self._actions)
        self._actions = None
        self.last_infos = out.infos
        dones = np.repeat(out.terminated | out.truncated, self.n)
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for b in np.flatnonzero(out.terminated | out.truncated):
            for i in range(self.n):
                infos[b * self.n + i] = {
                    "terminal_observation": out.final_obs[b, i],
                    "TimeLimit.truncated": bool(out.truncated[b]),
                    "is_success": bool(out.terminated[b]),
                    "distance_error": float(out.final_infos["distance_error"][b, i]),
                    "bearing_error": float(out.final_infos["bearing_error"][b, i]),
                    "formation_error": float(out.final_infos["formation_error"][b]),
                    "time": float(out.final_infos["time"][b]),
                }
        if self.render_mode is not None:
            for b, view in enumerate(self._views):
                view.record(_Slot(self.sim, b), restart=bool(dones[b * self.n]))
        obs = out.obs.reshape(self.num_envs, -1)
        rewards = out.rewards.reshape(-1).astype(np.float32)
        return obs, rewards, dones, infos

    def close(self) -> None:
        """Close the renderers."""
        for view in self._views:
            view.close()

    def get_images(self) -> Sequence[np.ndarray | None]:
        """One frame per slot (the pursuers of an episode share their episode's frame)."""
        if self.render_mode != "rgb_array":
            return [None] * self.num_envs
        frames = [view.draw(_Slot(self.sim, b)) for b, view in enumerate(self._views)]
        return [frames[slot // self.n] for slot in range(self.num_envs)]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attributes of a slot: this env's (``render_mode``, ``config``, ...) or a config
        field's value; every slot shares one configuration."""
        if attr_name in field_names():
            value = getattr(self.config, attr_name)
        elif attr_name in ("render_mode", "config", "n", "num_episodes"):
            value = getattr(self, attr_name)
        else:
            raise AttributeError(f"HuntingVecEnv slots have no attribute {attr_name!r}")
        return [value for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set a ``HuntingConfig`` field for every slot (validated; takes effect at once)."""
        if len(self._indices(indices)) != self.num_envs:
            raise ValueError("all slots share one configuration: set_attr needs indices=None")
        if attr_name not in field_names():
            raise AttributeError(f"{attr_name!r} is not a HuntingConfig field")
        config = self.config.replace(**{attr_name: value})
        if config.n_pursuers != self.n or config.obs_distance_clip != self.config.obs_distance_clip:
            raise ValueError(f"set_attr({attr_name!r}) would change the spaces; make a new env")
        self.sim.reconfigure(config)
        self.config = config

    def env_method(
        self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs
    ) -> list[Any]:
        """Call a method of this env once, e.g. ``env_method("seed", 3)``; the result is
        returned for every slot asked for."""
        method = getattr(self, method_name, None)
        if method_name.startswith("_") or not callable(method):
            raise AttributeError(f"HuntingVecEnv has no public method {method_name!r}")
        result = method(*method_args, **method_kwargs)
        return [result for _ in self._indices(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        """No slot is wrapped in a Gymnasium wrapper."""
        return [False for _ in self._indices(indices)]

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, (int, np.integer)):
            return [int(indices)]
        return list(indices if isinstance(indices, Iterable) else [indices])


class _Slot:
    """Episode ``b`` of a batch, seen as a one-episode batch by :class:`EpisodeView`."""

    def __init__(self, sim: BatchedHunting, b: int) -> None:
        self._sim, self._b = sim, b

    @property
    def state(self):
        state = self._sim.state
        return None if state is None else type(state)(*(x[self._b : self._b + 1] for x in state))

    def infos(self) -> dict[str, np.ndarray]:
        return {k: v[self._b : self._b + 1] for k, v in self._sim.infos().items()}
