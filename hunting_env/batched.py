"""``B`` hunting episodes stepped together, with seeding, time limits and auto-reset in one place.

This is the one stateful layer over the pure functions of ``sim.py``; the PettingZoo
environment (``B = 1``), the Gymnasium views and the vector environment all step through it.

Seeding: each episode slot owns a ``numpy.random.Generator``. Slot ``k`` seeded with ``seed``
uses ``default_rng(seed + k)`` (SB3's convention for vectorised environments), draws its starting
state from it at every reset, and draws the key of its in-episode noise from it too (``noise.py``).
A seeded episode is therefore the same bit for bit whether it runs alone or in any slot of a
batch of any size.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from hunting_env import kernels
from hunting_env.batch_step import EPISODE_INFO_KEYS, INFO_KEYS, BatchStep
from hunting_env.config import HuntingConfig
from hunting_env.dynamics import THETA, V
from hunting_env.observation import OBS_DIM, extend, observation_bounds, observe
from hunting_env.prey import AGENT
from hunting_env.prey_observation import observe_prey, prey_observation_bounds
from hunting_env.relative import Relative
from hunting_env.reward import formation_error, prey_reward, reward
from hunting_env.sim import (
    HuntingState,
    Measurement,
    draws_per_episode,
    episode_end,
    episode_time,
    initial_state,
    is_captured,
    is_newly_captured,
    measure,
    transition,
)
from hunting_env.validation import prey_action_batch, slot_seeds

BACKENDS = ("auto", "numpy", "numba")
"""``numpy``: the reference path; ``numba``: the compiled kernel (``kernels.py``, the ``fast``
extra); ``auto``: numba when it is installed."""

MAX_NUM_ENVS = 2**18
"""The largest batch: every episode owns a random generator (about 50 µs to make), so a larger
batch would take tens of seconds to set up, silently, and gigabytes at large team sizes."""


class BatchedHunting:
    """``num_envs`` independent episodes of one :class:`HuntingConfig`.

    Args:
        cfg: the task.
        num_envs: the batch size ``B``, from 1 to :data:`MAX_NUM_ENVS`.
        autoreset: reset an episode as soon as it ends (vector-environment semantics), returning
            its last observation in ``final_obs``.
        seed: passed to :meth:`seed`.
        backend: one of :data:`BACKENDS`. The two paths agree to float tolerance, not bit for
            bit; each is deterministic.
    """

    def __init__(
        self,
        cfg: HuntingConfig,
        num_envs: int = 1,
        autoreset: bool = False,
        seed: int | Sequence[int | None] | None = None,
        backend: str = "auto",
    ) -> None:
        if backend not in BACKENDS:
            raise ValueError(f"backend={backend!r} is invalid; allowed: {list(BACKENDS)}")
        if backend == "numba" and not kernels.AVAILABLE:
            raise ValueError("backend='numba' needs numba: pip install 'hunting-env[fast]'")
        if backend == "auto":
            backend = "numba" if kernels.AVAILABLE else "numpy"
        self.backend = backend
        self._params = kernels.kernel_params(cfg)
        if (
            isinstance(num_envs, bool)
            or not isinstance(num_envs, (int, np.integer))
            or not 1 <= num_envs <= MAX_NUM_ENVS
        ):
            raise ValueError(
                f"num_envs={num_envs!r} is invalid; allowed: an integer from 1 to "
                f"{MAX_NUM_ENVS:,} (each episode owns a random generator; for more, step "
                "several batches)"
            )
        self.cfg = cfg
        self.num_envs = int(num_envs)
        self.autoreset = autoreset
        self.obs_low, self.obs_high = observation_bounds(cfg)
        self.prey_is_agent = cfg.prey_mode == AGENT
        """Whether the prey is an agent: :meth:`step` then needs ``prey_actions``."""
        self._prey_obs: np.ndarray | None = None
        self._prey_bounds = prey_observation_bounds(cfg)
        self._no_prey_actions = np.zeros(self.num_envs)  # what the compiled step reads
        # the compiled step writes the version-0 fields; observation.extend adds the rest
        self._obs_low_v0 = np.ascontiguousarray(self.obs_low[:OBS_DIM])
        self._obs_high_v0 = np.ascontiguousarray(self.obs_high[:OBS_DIM])
        self._generators: list[np.random.Generator] = []
        self.seed(seed)
        self.state: HuntingState | None = None
        self._meas: Measurement | None = None  # built lazily from _rel and _err
        self._rel: np.ndarray | None = None  # (6, B, n), relative.Relative's fields
        self._err: np.ndarray | None = None  # (2, B, n): distance and bearing errors
        self._obs: np.ndarray | None = None
        # (formation error, captured, success, time), each (B,): the infos of every episode
        self._episode_infos: tuple[np.ndarray, ...] = ()
        # Step of each episode's first capture, -1 before it: what ``is_success`` reports when
        # capture does not end the episode.
        self._first_capture = np.full(self.num_envs, -1, dtype=np.int64)

    # --- seeding and reset ---------------------------------------------------------------------
    def seed(self, seed: int | Sequence[int | None] | None = None) -> None:
        """Seed every slot: an int ``s`` gives slot ``k`` the seed ``s + k``; a sequence gives one
        seed (or ``None`` for fresh entropy) per slot; ``None`` seeds all from fresh entropy."""
        seeds = slot_seeds(seed, self.num_envs)
        self._generators = [np.random.default_rng(value) for value in seeds]

    def reconfigure(self, cfg: HuntingConfig) -> None:
        """Switch to another configuration of the same team size and observation bounds."""
        if (
            cfg.n_pursuers != self.cfg.n_pursuers
            or cfg.obs_distance_clip != self.cfg.obs_distance_clip
            or cfg.obs_version != self.cfg.obs_version
            or (cfg.prey_mode == AGENT) != self.prey_is_agent
        ):
            raise ValueError(
                "reconfigure() cannot change n_pursuers, obs_distance_clip, obs_version or "
                "whether the prey is an agent (prey_mode='agent')"
            )
        self.cfg = cfg
        self._params = kernels.kernel_params(cfg)

    def use_generators(self, generators: Sequence[np.random.Generator]) -> None:
        """Draw each slot's episodes from the given generators (e.g. Gymnasium's ``np_random``)."""
        if len(generators) != self.num_envs:
            raise ValueError(f"got {len(generators)} generators for {self.num_envs} episodes")
        self._generators = list(generators)

    def reset(self, indices: np.ndarray | None = None) -> np.ndarray:
        """Start new episodes in the slots ``indices`` (all when ``None``); returns the
        observations ``(B, n, obs_dim(cfg))`` of every slot."""
        if indices is None or self.state is None:
            indices = np.arange(self.num_envs)
            fresh = self._draw_initial_state(indices)
            self.state = fresh
            self._first_capture[:] = -1
        else:
            indices = np.asarray(indices, dtype=np.int64).reshape(-1)
            bad = indices[(indices < 0) | (indices >= self.num_envs)]
            if bad.size:
                raise ValueError(
                    f"reset(indices=...) names slots {bad.tolist()}; "
                    f"allowed: 0..{self.num_envs - 1}"
                )
            if indices.size:
                fresh = self._draw_initial_state(indices)
                self.state = HuntingState(
                    *(_replace_rows(old, new, indices) for old, new in zip(self.state, fresh))
                )
                self._first_capture[indices] = -1
        self._set_measurement(measure(self.state, self.cfg))
        fresh_infos = self._episode_infos_of(self._meas, is_captured(self.state, self.cfg))
        if self._episode_infos and len(indices) < self.num_envs:
            # the other episodes keep the infos their own step wrote, on either backend
            fresh_infos = tuple(
                _replace_rows(old, new[indices], indices)
                for old, new in zip(self._episode_infos, fresh_infos)
            )
        self._episode_infos = fresh_infos
        obs = observe(
            self._meas, self.state.pursuers[..., V], self.cfg, (self.obs_low, self.obs_high)
        )
        self._obs = self._extend(obs)
        self._observe_prey()
        return self._obs

    def _episode_infos_of(self, meas: Measurement, captured: np.ndarray) -> tuple:
        """The per-episode infos (formation error, captured, success, time), as the compiled
        step writes them."""
        team_error = np.add.reduce(formation_error(meas, self.cfg), axis=-1) / self.cfg.n_pursuers
        success = self._first_capture >= 0
        return team_error, captured, success, episode_time(self.state.step, self.cfg.dt)

    def _set_measurement(self, meas: Measurement) -> None:
        self._meas = meas
        self._err = np.stack([meas.err_r, meas.err_beta])

    def _extend(self, obs: np.ndarray) -> np.ndarray:
        """The configured observation version from the version-0 fields of the current state."""
        if self.cfg.obs_version == 0:
            return obs
        state = self.state
        return extend(
            obs,
            self.measurement,
            state.pursuers[..., V],
            state.prey[:, THETA],
            state.controls[:, -1, 1],
            self.cfg,
        )

    def _observe_prey(self) -> None:
        if self.prey_is_agent:
            controls = self.state.controls[:, -1, 1]
            rel = self.measurement.rel
            bounds = self._prey_bounds
            self._prey_obs = observe_prey(self.state.bodies, controls, rel, self.cfg, bounds)

    def _draw_initial_state(self, indices: np.ndarray) -> HuntingState:
        count = draws_per_episode(self.cfg)
        uniforms = np.empty((len(indices), count))
        keys = np.empty(len(indices), dtype=np.uint64)
        for row, slot in enumerate(indices):
            rng = self._generators[slot]
            uniforms[row] = rng.random(count)
            keys[row] = rng.integers(0, np.iinfo(np.uint64).max, dtype=np.uint64, endpoint=True)
        return initial_state(self.cfg, uniforms, keys)

    # --- stepping ------------------------------------------------------------------------------
    def step(
        self,
        actions: np.ndarray,
        with_infos: bool = True,
        prey_actions: np.ndarray | None = None,
    ) -> BatchStep:
        """Advance every slot by one step with normalised actions ``(B, n, 2)``.

        ``prey_actions`` are the prey's normalised turn rates, ``B`` finite numbers (``(B,)``
        or ``(B, 1)``), needed when the prey is an agent (``prey_mode="agent"``) and refused
        otherwise; each is clipped to ``[-1, 1]`` and scaled by ``prey_omega_max``.

        ``with_infos=False`` leaves ``BatchStep.infos`` ``None`` (without auto-reset), for a
        caller that reads :meth:`info_values` instead.

        The capture bonus is paid on the step the hold time is first completed; with
        ``terminate_on_capture=False`` the episode goes on and the bonus is not paid again
        until the ring has been broken and formed anew.

        Out-of-range actions are clipped to ``[-1, 1]``. A wrong shape raises ``ValueError``
        here, on both backends; the finer checks (NaN, dtype) are the API layers' job, since
        they know the agents' names for the message.
        """
        if self.state is None:
            raise RuntimeError("step() called before reset(): call reset() first")
        cfg = self.cfg
        actions = np.asarray(actions)
        expected = (self.num_envs, cfg.n_pursuers, 2)
        if actions.shape != expected:
            raise ValueError(f"actions have shape {actions.shape}; allowed: {expected}")
        prey_actions = prey_action_batch(prey_actions, self.num_envs, self.cfg.prey_mode)
        if self.backend == "numba":
            obs, rewards, terminated, truncated = self._step_compiled(actions, prey_actions)
        else:
            self.state, meas = transition(self.state, actions, cfg, prey_actions)
            self._set_measurement(meas)
            captured = is_captured(self.state, cfg)
            rewards = reward(meas, actions, is_newly_captured(self.state, cfg), cfg)
            obs = observe(meas, self.state.pursuers[..., V], cfg, (self.obs_low, self.obs_high))
            newly = captured & (self._first_capture < 0)
            self._first_capture[newly] = self.state.step[newly]
            self._episode_infos = self._episode_infos_of(meas, captured)
            terminated, truncated = episode_end(captured, self.state.step, cfg)
        obs = self._obs = self._extend(obs)
        self._observe_prey()
        prey_obs = self._prey_obs
        infos = self.infos() if with_infos or self.autoreset else None
        final_obs = final_infos = final_prey_obs = None
        if self.autoreset:
            done = np.flatnonzero(terminated | truncated)
            if done.size:
                final_obs, final_infos = obs.copy(), infos
                final_prey_obs = None if prey_obs is None else prey_obs.copy()
                obs = self.reset(done)
                prey_obs = self._prey_obs
                infos = self.infos()
        prey_rewards = prey_reward(rewards) if self.prey_is_agent else None
        return BatchStep(
            obs, rewards, terminated, truncated, infos, final_obs, final_infos,
            prey_obs, prey_rewards, final_prey_obs,
        )  # fmt: skip

    def _step_compiled(
        self, actions: np.ndarray, prey_actions: np.ndarray | None
    ) -> tuple[np.ndarray, ...]:
        s = self.state
        out = kernels.StepOutputs.allocate(self.num_envs, self.cfg.n_pursuers)
        kernels.step_kernel_for_registry()(
            s.bodies,
            s.slots,
            s.prey_mode,
            s.prey_random_turn,
            s.noise_key,
            s.step,
            s.hold_steps,
            self._first_capture,
            np.ascontiguousarray(actions, dtype=np.float64),
            self._no_prey_actions if prey_actions is None else prey_actions,
            self._params,
            self._obs_low_v0,
            self._obs_high_v0,
            tuple(out),
        )
        self.state = HuntingState(
            out.bodies,
            out.controls,
            s.slots,
            s.prey_mode,
            out.random_turn,
            s.noise_key,
            out.step,
            out.hold_steps,
        )
        self._meas = None  # built from these when read (most steps never read it)
        self._rel, self._err = out.rel, out.err
        self._episode_infos = (out.formation_error, out.captured, out.success, out.time)
        return out.obs, out.rewards, out.terminated, out.truncated

    # --- reading the state ---------------------------------------------------------------------
    @property
    def measurement(self) -> Measurement:
        """Relative kinematics and formation errors of the current state."""
        if self.state is None:
            raise RuntimeError("no measurement before reset()")
        if self._meas is None:
            self._meas = Measurement(Relative(*self._rel), self._err[0], self._err[1])
        return self._meas

    def infos(self) -> dict[str, np.ndarray]:
        """Information about the current state of every slot (keys :data:`INFO_KEYS`)."""
        distance_error, bearing_error = self._err.copy()
        infos = {"distance_error": distance_error, "bearing_error": bearing_error}
        for key, values in zip(EPISODE_INFO_KEYS, self._episode_infos):
            infos[key] = values.copy()
        return {key: infos[key] for key in INFO_KEYS}

    def info_values(self, index: int) -> tuple[list[float], list[float], dict[str, Any]]:
        """The :meth:`infos` of episode ``index`` as Python values: the distance and the bearing
        error of each pursuer, and the episode's own values (the other keys)."""
        distances, bearings = self._err[:, index].tolist()
        shared = {
            key: values.item(index) for key, values in zip(EPISODE_INFO_KEYS, self._episode_infos)
        }
        return distances, bearings, shared

    def episode_success(self) -> np.ndarray:
        """``(B,)`` bool: whether each episode's prey has been captured (the ``is_success``
        info), without copying the other infos."""
        return self._episode_infos[2]

    def observations(self) -> np.ndarray:
        """The current observations ``(B, n, OBS_DIM)``."""
        return self._obs

    def prey_observations(self) -> np.ndarray:
        """The prey's current observations ``(B, prey_obs_dim(n))`` (``prey_mode="agent"``)."""
        if not self.prey_is_agent:
            raise RuntimeError(
                f"the prey is scripted (prey_mode={self.cfg.prey_mode!r}); it observes only "
                "with prey_mode='agent'"
            )
        if self._prey_obs is None:
            raise RuntimeError("no prey observation before reset()")
        return self._prey_obs

    def prey_observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of :meth:`prey_observations`, ``(prey_obs_dim(n),)`` each."""
        low, high = self._prey_bounds
        return low.copy(), high.copy()

    def global_state(self) -> np.ndarray:
        """``(B, n * OBS_DIM + 1)`` float32 for centralised critics: every pursuer's observation
        followed by the prey's current turn rate over its bound (0 when the bound is 0)."""
        obs = self._obs
        turn = self.state.controls[:, -1, 1] / max(self.cfg.prey_omega_max, 1e-12)
        return np.concatenate(
            [obs.reshape(self.num_envs, -1), np.clip(turn, -1.0, 1.0)[:, None]], axis=1
        ).astype(np.float32)

    def global_state_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of :meth:`global_state`, ``(n * OBS_DIM + 1,)`` each."""
        n = self.cfg.n_pursuers
        low = np.concatenate([np.tile(self.obs_low, n), [-1.0]]).astype(np.float32)
        high = np.concatenate([np.tile(self.obs_high, n), [1.0]]).astype(np.float32)
        return low, high


def _replace_rows(old: np.ndarray, new: np.ndarray, rows: np.ndarray) -> np.ndarray:
    out = old.copy()
    out[rows] = new
    return out


__all__ = ["INFO_KEYS", "OBS_DIM", "BatchStep", "BatchedHunting"]
