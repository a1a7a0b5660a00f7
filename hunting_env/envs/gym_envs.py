"""Gymnasium single-agent views of the hunting task, registered for ``gymnasium.make``.

* ``hunting_env/HuntingCentralized-v0``: one agent controls every pursuer.
* ``hunting_env/HuntingSinglePursuer-v0``: one learning pursuer; its teammates are driven by a
  policy passed in (the paper's cooperative Lyapunov law by default).
* ``-v1`` of each: the same with the version-1 observation (``obs_version=1``); ``-v2``, with
  the version-2 reward as well (``reward_version=2``; ``constructors.ENV_VERSIONS``).

Both step the same batched core as the PettingZoo environment (``B = 1``), and seed it from
Gymnasium's ``np_random``, so ``reset(seed=s)`` here starts the same episode as
``parallel_env().reset(seed=s)``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from hunting_env.baselines.lyapunov import CooperativeLyapunovPolicy
from hunting_env.baselines.memory import start_episodes
from hunting_env.baselines.registry import refuse_unplayed_members, scripted_team
from hunting_env.config import HuntingConfig, make_config
from hunting_env.config.versions import ENV_VERSIONS
from hunting_env.core.batched import INFO_KEYS, BatchedHunting
from hunting_env.core.validation import (
    batch_actions,
    check_render_mode,
    check_seed,
    prey_action_shape,
    refuse_agent_prey,
)
from hunting_env.envs.render import EpisodeView
from hunting_env.observe.observation import OBS_DIM, fit_policy

TeammatePolicy = Callable[[np.ndarray], np.ndarray]
"""Maps observations ``(k, OBS_DIM)`` float32 to normalised actions ``(k, 2)``."""


class _HuntingGymBase(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}
    drives_the_prey = False
    """Whether the view's learner is the prey (``prey_mode="agent"``); else the pursuers."""

    def __init__(
        self,
        config: HuntingConfig | None = None,
        scenario: str | None = None,
        render_mode: str | None = None,
        backend: str = "auto",
        **overrides: Any,
    ) -> None:
        check_render_mode(render_mode, self.metadata["render_modes"])
        self.config = make_config(config, scenario, overrides)
        if not self.drives_the_prey:
            refuse_agent_prey(self.config.prey_mode, type(self).__name__)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": max(1, round(1.0 / self.config.dt))}
        self._backend = backend
        self._build(self.config)

    def _build(self, config: HuntingConfig) -> None:
        self.config = config
        self.sim = BatchedHunting(config, num_envs=1, backend=self._backend)
        self._view = EpisodeView(config, self.render_mode)

    def _reset_sim(self, seed: int | None, options: dict | None) -> np.ndarray:
        super().reset(seed=check_seed(seed))
        if options:
            raise ValueError(f"reset options {sorted(options)} are not supported; pass None")
        # One generator: Gymnasium's np_random drives the episode's starting state and noise.
        self.sim.use_generators([self.np_random])
        obs = self.sim.reset()[0]
        self._view.record(self.sim, restart=True)
        return obs

    def _info(self, info: dict[str, np.ndarray] | None = None) -> dict[str, Any]:
        info = self.sim.infos() if info is None else info
        return {
            key: info[key][0].copy() if info[key].ndim > 1 else info[key][0].item()
            for key in INFO_KEYS
        }

    def _step_sim(self, actions: np.ndarray, prey_action: np.ndarray | None = None):
        if self.sim.state is None:
            raise RuntimeError("step() called before reset()")
        out = self.sim.step(actions[None], prey_actions=prey_action)
        self._view.record(self.sim)
        return out

    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array'")
            return None
        return self._view.draw(self.sim)

    def close(self) -> None:
        self._view.close()


class CentralizedHuntingEnv(_HuntingGymBase):
    """One agent controls all ``n`` pursuers.

    ## Action Space
    ``Box(-1, 1, (2 n,), float32)``: pursuer ``i``'s normalised ``(a, omega)`` at ``[2i, 2i+1]``.

    ## Observation Space
    ``Box((n * d,), float32)``: the pursuers' PettingZoo observations (``d = 12`` in v0, 19 in
    v1), concatenated in order.

    ## Rewards
    The mean of the pursuers' rewards (see ``HuntingParallelEnv``).

    ## Episode End
    As ``HuntingParallelEnv``: termination on capture, truncation after ``max_cycles``.
    """

    def __init__(self, config: HuntingConfig | None = None, **kwargs: Any) -> None:
        super().__init__(config, **kwargs)
        n = self.config.n_pursuers
        self.observation_space = spaces.Box(
            np.tile(self.sim.obs_low, n), np.tile(self.sim.obs_high, n), dtype=np.float32
        )
        self.action_space = spaces.Box(-1.0, 1.0, (2 * n,), dtype=np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode; ``seed`` as ``parallel_env().reset(seed=...)``."""
        return self._reset_sim(seed, options).reshape(-1).copy(), self._info()

    def step(self, action: Any):
        """Step every pursuer with its two entries of ``action``."""
        n = self.config.n_pursuers
        actions = batch_actions(action, (n, 2), who="action")
        out = self._step_sim(actions)
        return (
            out.obs[0].reshape(-1).copy(),
            float(out.rewards[0].mean()),
            bool(out.terminated[0]),
            bool(out.truncated[0]),
            self._info(out.infos),
        )


class SinglePursuerHuntingEnv(_HuntingGymBase):
    """One learning pursuer among scripted teammates.

    ## Action Space
    ``Box(-1, 1, (2,), float32)``: the learner's normalised ``(a, omega)``.

    ## Observation Space
    ``Box((d,), float32)``: the learner's PettingZoo observation (``d = obs_dim(config)``).

    ## Rewards
    The learner's own reward (see ``HuntingParallelEnv``).

    ## Arguments
    * ``learner``: index of the learning pursuer (default 0).
    * ``teammate_policy``: a callable from observations ``(n-1, d)`` to actions ``(n-1, 2)``.
      ``None`` (default) uses ``hunting_env.baselines.CooperativeLyapunovPolicy(config)``,
      the paper's law (eq. 23).
    """

    def __init__(
        self,
        config: HuntingConfig | None = None,
        learner: int = 0,
        teammate_policy: TeammatePolicy | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(config, **kwargs)
        n = self.config.n_pursuers
        if (
            isinstance(learner, bool)
            or not isinstance(learner, (int, np.integer))
            or not 0 <= learner < n
        ):
            raise ValueError(f"learner={learner!r} is invalid; allowed: an integer in [0, {n - 1}]")
        self.learner = int(learner)
        if teammate_policy is None:
            teammate_policy = CooperativeLyapunovPolicy(self.config)
        if not callable(teammate_policy):
            raise ValueError(
                "teammate_policy must be callable: observations (k, d) -> actions (k, 2)"
            )
        self.teammate_policy = teammate_policy
        self._teammates = np.array([i for i in range(n) if i != self.learner])
        self.observation_space = spaces.Box(self.sim.obs_low, self.sim.obs_high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
        self._last_obs: np.ndarray | None = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode; returns the learner's observation."""
        self._last_obs = self._reset_sim(seed, options)
        return self._last_obs[self.learner].copy(), self._info()

    def step(self, action: Any):
        """Step the learner with ``action`` and the teammates with their policy."""
        if self._last_obs is None:
            raise RuntimeError("step() called before reset()")
        n = self.config.n_pursuers
        actions = np.zeros((n, 2))
        actions[self.learner] = batch_actions(action, (2,), who="action")
        teammate_actions = batch_actions(
            self.teammate_policy(self._last_obs[self._teammates]),
            (n - 1, 2),
            who="teammate_policy's actions",
        )
        actions[self._teammates] = teammate_actions
        out = self._step_sim(actions)
        self._last_obs = out.obs[0]
        return (
            self._last_obs[self.learner].copy(),
            float(out.rewards[0, self.learner]),
            bool(out.terminated[0]),
            bool(out.truncated[0]),
            self._info(out.infos),
        )


class PreyHuntingEnv(_HuntingGymBase):
    """One learning prey against a pursuer team (``prey_mode="agent"``, whatever the
    configuration says).

    ## Action Space
    ``Box(-1, 1, (1,), float32)``: the prey's turn rate over ``prey_omega_max``, at its
    constant speed. With ``prey_action="turn_and_speed"``, ``Box(-1, 1, (2,), float32)``:
    ``(a / prey_a_max, omega / prey_omega_max)``, its speed within ``[0, prey_v_max]``.

    ## Observation Space
    ``Box((2 + 7 n,), float32)``: the prey's own PettingZoo observation (``prey_0``; the
    layout is in ``hunting_env.observe.prey_observation``), with its own speed after the
    pursuers' blocks under ``prey_action="turn_and_speed"``.

    ## Rewards
    The prey's zero-sum reward: the negative of the pursuers' team mean, capture bonus included.

    ## Episode End
    As ``HuntingParallelEnv``. ``info["is_success"]`` is the prey's success: ``True`` while the
    pursuers have not captured it (``info["captured"]`` is the team's capture test).

    ## Arguments
    * ``pursuers``: the team, a policy name (``hunting_env.baselines.POLICIES``, default
      ``"cooperative"``, the paper's law) or a batched callable
      ``obs (1, n, d) -> actions (1, n, 2)``; a trained team's run folder is loaded with
      ``hunting_env.training.runs.resolve.team_policy(folder, config)``.
    """

    drives_the_prey = True

    def __init__(
        self, config: HuntingConfig | None = None, pursuers: Any = "cooperative", **kwargs: Any
    ) -> None:
        super().__init__(config, **{**kwargs, "prey_mode": "agent"})
        task, self.pursuers = fit_policy(scripted_team(pursuers, self.config), self.config)
        refuse_unplayed_members([self.pursuers], 1)  # one episode at a time: one member plays
        if task != self.config:  # the pursuers observe as their run was trained to
            self._build(task)
        low, high = self.sim.prey_observation_bounds()
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self._prey_shape = prey_action_shape(self.config.prey_action)
        self.action_space = spaces.Box(-1.0, 1.0, self._prey_shape, dtype=np.float32)

    def _prey_info(self, info: dict[str, np.ndarray] | None = None) -> dict[str, Any]:
        out = self._info(info)
        out["is_success"] = not out["is_success"]
        return out

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode; returns the prey's observation."""
        self._reset_sim(seed, options)
        start_episodes(self.pursuers, np.ones(1, dtype=bool))  # a team with memory forgets
        return self.sim.prey_observations()[0].copy(), self._prey_info()

    def step(self, action: Any):
        """Step the prey with ``action`` and the pursuers with their policy."""
        if self.sim.state is None:
            raise RuntimeError("step() called before reset()")
        prey_action = batch_actions(action, self._prey_shape, who="action")[None]
        n = self.config.n_pursuers
        team = batch_actions(
            self.pursuers(self.sim.observations()), (1, n, 2), who="the pursuers' actions"
        )
        out = self._step_sim(team[0], prey_action)
        return (
            out.prey_obs[0].copy(),
            float(out.prey_rewards[0]),
            bool(out.terminated[0]),
            bool(out.truncated[0]),
            self._prey_info(out.infos),
        )


def register_envs() -> None:
    """Register the views with Gymnasium (idempotent)."""
    for name, entry in (
        ("HuntingCentralized", "CentralizedHuntingEnv"),
        ("HuntingSinglePursuer", "SinglePursuerHuntingEnv"),
        ("HuntingPrey", "PreyHuntingEnv"),
    ):
        for version, fixed in ENV_VERSIONS.items():
            env_id = f"hunting_env/{name}-v{version}"
            if env_id not in gym.registry:
                gym.register(
                    id=env_id,
                    entry_point=f"hunting_env.envs.gym_envs:{entry}",
                    kwargs=dict(fixed),
                )


__all__ = ["OBS_DIM", "CentralizedHuntingEnv", "SinglePursuerHuntingEnv", "register_envs"]
