"""The PettingZoo parallel environment of cooperative hunting."""

from __future__ import annotations

import functools
import warnings
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from hunting_env.config import HuntingConfig, make_config
from hunting_env.core.batched import BatchedHunting
from hunting_env.core.validation import actions_by_agent, check_render_mode, prey_action_shape
from hunting_env.envs.render import EpisodeView
from hunting_env.model.prey import AGENT

PREY_AGENT = "prey_0"
"""The prey's agent name, when it is an agent (``prey_mode="agent"``)."""

RESET_OPTIONS: tuple[str, ...] = ()
"""Reset options the environment understands (none yet); others are ignored with a warning."""


class HuntingParallelEnv(ParallelEnv):
    """Cooperative hunting: ``n`` car-like pursuers encircle a fleeing prey.

    ====================  ==========================================================
    Import                ``from hunting_env import hunting_v1; env = hunting_v1.parallel_env()``
    Agents                ``pursuer_0 ... pursuer_{n-1}`` (``n = 3`` by default), then
                          ``prey_0`` with ``prey_mode="agent"``
    Action shape          ``(2,)`` per pursuer; ``(1,)`` for ``prey_0`` (``(2,)`` with
                          ``prey_action="turn_and_speed"``)
    Action values         ``Box(-1, 1, (2,), float32)``; ``Box(-1, 1, (1,), float32)``
    Observation shape     ``(d,)`` per pursuer: ``d = 12`` (v0), ``19`` (v1), plus the
                          world's fields where configured; ``(2 + 7 n,)`` for ``prey_0``
                          (``(30,)`` at every ``n`` with ``prey_obs_version=1``)
    Observation values    ``Box``, bounded; layout in ``hunting_env.observe.observation``
    State shape           ``(d n + 1,)``, plus ``n^2`` on a communication graph
    ====================  ==========================================================

    ## Description

    The pursuers are unicycles with state ``(x, y, theta, v)`` driven by an acceleration and a
    turn rate; they must take up equally spaced slots on a circle of radius ``r0`` around a prey
    that runs at constant speed and steers to escape (straight, reactive as in eq. 26 of the
    paper, reactive with random disturbances, or random turns). The scripted baseline is the
    paper's Lyapunov cooperative controller (``hunting_env.baselines.lyapunov``), which acts
    through the same observations and actions as a learned policy.

    ## Action Space

    Per pursuer ``Box(-1, 1, (2,), float32)``: ``(a / a_max, omega / omega_max)``. Finite values
    outside ``[-1, 1]`` are clipped; NaN or infinite values, wrong shapes, non-numeric dtypes,
    missing or unknown agents raise ``ValueError``. Speed is kept in ``[v_min, v_max]``.

    With ``prey_mode="agent"`` the prey is the agent ``prey_0``, with the action
    ``Box(-1, 1, (1,), float32)``: its turn rate over ``prey_omega_max``, at the scenario's
    constant prey speed. The paper's prey (eq. 26) steers and never changes speed, so the
    learned prey plays the same game as the scripted ones and the two can be compared. With
    ``prey_action="turn_and_speed"`` its action is ``Box(-1, 1, (2,), float32)``,
    ``(a / prey_a_max, omega / prey_omega_max)``, its speed kept within ``[0, prey_v_max]``
    (from ``prey_speed`` at reset), and its observation ends with its own speed.

    ## Observation Space

    Per pursuer, float32 values, egocentric and normalised (see ``hunting_env.observe.observation``
    for the tables). Version 0 (12 values): its distance and line-of-sight error to its slot,
    the range rate and tangential rate, its speed, its heading relative to the line of sight,
    the team's mean formation error and ``1/n``; everything the cooperative law needs.
    Version 1 (19 values, ``obs_version=1``) appends the prey's turn rate and its heading
    relative to the line of sight (without which the observation is not Markov against a
    steering prey), fine-scale errors and the pursuer's velocity across and along the line of
    sight.

    Where the configuration has obstacles (``obs_obstacles``), an arena or a mixed team, the
    nearest obstacles and wall and the pursuer's own limits follow, by name
    (``hunting_env.observe.world_observation``). Sensing noise, delay and dropped measurements
    (``sensing_noise``, ``sensing_delay``, ``sensing_dropout``) act on these observations; on a
    communication graph (``comm_graph``) the team terms sum only what the pursuer hears.

    ``prey_0`` sees its own last turn rate, ``1/n``, and every pursuer, nearest first, in its
    own frame: distance ``r / (r + r0)``, bearing (sine, cosine), range rate, heading (sine,
    cosine) and speed relative to its own (``hunting_env.observe.prey_observation`` has the table).

    ## Rewards

    Version 2 (``reward_version=2``, the default; ``Hunting-v2``), per pursuer: the step's
    decrease of its distance from its slot in units of ``r0``, times ``shaping_weight`` (5;
    potential-based shaping), minus ``slot_weight`` (0.05) times ``1 - exp(-(e_r/tol_r)^2/2 -
    (e_beta/tol_beta)^2/2)``, minus ``0.01 |action|^2``, plus ``capture_reward`` (10) at capture,
    minus ``contact_weight`` (0.1) for a step in which it touched an obstacle, a wall or another
    pursuer (``infos["collisions"]``). Capturing, and sooner rather than later, is the optimum at
    every discount; episodes return tens. Version 1 (``Hunting-v0``, ``-v1``):
    ``-(min(|e_r|/r0, 10) + |e_beta|/pi)`` plus the Gaussian, minus ``0.01 |action|^2``, plus
    ``capture_bonus`` (100), minus ``reward_collision_weight`` (1) for a contact. Weights are
    config fields (docs/environments/hunting.md, "Rewards"; ``hunting_env.model.reward``);
    ``reward_sharing='team'`` pays each the team mean. ``prey_0`` receives the negative of the
    pursuers' team mean, capture included: a zero-sum game with the team.

    ## Starting State

    Random by default: prey at the origin with a uniform heading; pursuers at uniform bearings
    and distances in ``[20, 60]`` m, uniform headings, speed 0. ``HuntingConfig.paper_case_a()``
    and ``paper_case_b()`` give the paper's initial state. Slots are assigned at reset
    (``slot_assignment``: ``nearest`` by default, or ``fixed``). Obstacles, if any, are placed
    anew at every reset, clear of the robots and of the desired circle
    (``hunting_env.model.world``).

    ## Episode End

    Termination: capture, i.e. every pursuer within ``capture_tol_r`` (1 m) of ``r0`` and
    ``capture_tol_beta`` (0.1 rad) of its slot, held for ``capture_hold_time`` (1 s). All agents
    end together. Truncation: after ``max_cycles`` steps (500, i.e. 50 s at ``dt = 0.1``).
    With ``terminate_on_capture=False`` capture does not end the episode (it is reported in
    ``infos["is_success"]`` from then on, and the bonus is paid once).

    ## Arguments

    ``parallel_env(config=None, scenario=None, render_mode=None, render_size=600, backend="auto",
    **overrides)``: a ``HuntingConfig`` or a scenario name (``HuntingConfig.from_scenario``), the
    frame size in pixels, the simulator path (``numpy``, ``numba`` or ``auto``: numba when it is
    installed), and any config field as a keyword, e.g. ``parallel_env(n_pursuers=6,
    prey_mode="straight")``.

    ## Version History

    * v2: the reward of ``reward_version=2``: potential-based shaping of each pursuer's distance
      from its slot, a bounded in-slot cost and a capture reward of 10, so that capture is the
      optimum at every discount and episodes return tens; observation, dynamics unchanged.
    * v1: the observation gains the prey's turn rate and relative heading, fine-scale errors
      and the velocity components (19 values); dynamics and rewards unchanged.
    * v0: initial release.
    """

    metadata = {
        "name": "hunting_v0",
        "render_modes": ["human", "rgb_array"],
        "render_fps": 10,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        config: HuntingConfig | None = None,
        scenario: str | None = None,
        render_mode: str | None = None,
        render_size: int = 600,
        backend: str = "auto",
        **overrides: Any,
    ) -> None:
        check_render_mode(render_mode, self.metadata["render_modes"])
        self.config = make_config(config, scenario, overrides)
        self.render_mode = render_mode
        self.metadata = {
            **self.metadata,
            "name": f"hunting_v{2 if self.config.reward_version == 2 else self.config.obs_version}",
            "render_fps": max(1, round(1.0 / self.config.dt)),
        }
        self.pursuers = [f"pursuer_{i}" for i in range(self.config.n_pursuers)]
        """The pursuers' agent names, in order."""
        self.prey_agent = PREY_AGENT if self.config.prey_mode == AGENT else None
        """``prey_0`` when the prey is an agent, else ``None``."""
        self.possible_agents = self.pursuers + ([PREY_AGENT] if self.prey_agent else [])
        self.agents: list[str] = []
        # the environment hands out copies and Python values only: its core may reuse its arrays
        self.sim = BatchedHunting(self.config, num_envs=1, backend=backend, reuse_outputs=True)
        low, high = self.sim.obs_low, self.sim.obs_high
        self._observation_space = spaces.Box(low, high, dtype=np.float32)
        self._action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
        if self.prey_agent:
            prey_low, prey_high = self.sim.prey_observation_bounds()
            self._prey_observation_space = spaces.Box(prey_low, prey_high, dtype=np.float32)
            self._prey_action_shape = prey_action_shape(self.config.prey_action)
            self._prey_action_space = spaces.Box(
                -1.0, 1.0, self._prey_action_shape, dtype=np.float32
            )
        state_low, state_high = self.sim.global_state_bounds()
        self.state_space = spaces.Box(state_low, state_high, dtype=np.float32)
        self._view = EpisodeView(self.config, render_mode, render_size)

    @functools.cache
    def observation_space(self, agent: str) -> spaces.Box:
        self._check_agent(agent)
        if agent == self.prey_agent:
            return self._prey_observation_space
        return self._observation_space

    @functools.cache
    def action_space(self, agent: str) -> spaces.Box:
        self._check_agent(agent)
        if agent == self.prey_agent:
            return self._prey_action_space
        return self._action_space

    def _check_agent(self, agent: str) -> None:
        if agent not in self.possible_agents:
            raise ValueError(f"unknown agent {agent!r}; agents are {self.possible_agents}")

    def reset(
        self, seed: int | None = None, options: dict | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        """Start an episode; ``seed`` seeds it (the same seed, the same episode)."""
        if options:
            unknown = sorted(set(options) - set(RESET_OPTIONS))
            if unknown:
                # PettingZoo's own API test passes arbitrary options, so these are not errors.
                warnings.warn(
                    f"reset options {unknown} are not used; known options: {list(RESET_OPTIONS)}",
                    stacklevel=2,
                )
        if seed is not None:
            self.sim.seed(seed)
        obs = self.sim.reset()[0]
        self.agents = self.possible_agents[:]
        self._view.record(self.sim, restart=True)
        return self._per_agent(obs), self._infos()

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        """Step every live pursuer with its action; all agents end together."""
        if self.sim.state is None:
            raise RuntimeError("step() called before reset(): call reset() first")
        batch, prey_action = actions_by_agent(
            actions, self.agents, self.possible_agents, self.prey_agent,
            self._prey_action_shape if self.prey_agent else (1,),
        )  # fmt: skip
        if prey_action is not None:
            prey_action = prey_action[None]
        out = self.sim.step(batch[None], with_infos=False, prey_actions=prey_action)
        terminated, truncated = out.terminated.item(0), out.truncated.item(0)
        agents = self.agents
        observations = self._per_agent(out.obs[0])
        rewards = dict(zip(self.pursuers, out.rewards[0].tolist()))
        if self.prey_agent:
            rewards[self.prey_agent] = out.prey_rewards.item(0)
        terminations = dict.fromkeys(agents, terminated)
        truncations = dict.fromkeys(agents, truncated)
        infos = self._infos()
        if terminated or truncated:
            self.agents = []
        self._view.record(self.sim)
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def state(self) -> np.ndarray:
        """The global state (every pursuer's observation and the prey's turn rate)."""
        if self.sim.state is None:
            raise RuntimeError("state() called before reset()")
        return self.sim.global_state()[0]

    def render(self) -> np.ndarray | None:
        """An ``rgb_array`` frame, or draw the ``human`` window and return ``None``."""
        if self.render_mode is None:
            warnings.warn(
                "render() called without a render_mode; pass render_mode='rgb_array'", stacklevel=2
            )
            return None
        return self._view.draw(self.sim)

    def close(self) -> None:
        """Close the renderer, if one was opened."""
        self._view.close()

    def _per_agent(self, obs: np.ndarray) -> dict[str, np.ndarray]:
        # One copy for the team: the caller owns the arrays, and state() keeps reading the
        # core's own buffer whatever is done to them.
        observations = dict(zip(self.pursuers, obs.copy()))
        if self.prey_agent:
            observations[self.prey_agent] = self.sim.prey_observations()[0].copy()
        return observations

    def _infos(self) -> dict[str, dict[str, Any]]:
        distances, bearings, collisions, shared = self.sim.info_values(0)
        # in the order of INFO_KEYS: the pursuer's errors, the episode's values, its contacts
        infos = {
            agent: {"distance_error": d, "bearing_error": b, **shared, "collisions": c}
            for agent, d, b, c in zip(self.pursuers, distances, bearings, collisions)
        }
        if self.prey_agent:
            infos[self.prey_agent] = dict(shared)  # the episode's own values
        return infos
