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

import numpy as np

from hunting_env.config import HuntingConfig
from hunting_env.core import compiled_step
from hunting_env.core.numpy_step import episode_infos, numpy_step, observe_v0
from hunting_env.core.outputs import EPISODE_INFO_KEYS, INFO_KEYS, BatchStep, StepParams
from hunting_env.core.validation import (
    check_num_envs,
    check_reconfiguration,
    prey_action_batch,
    slot_indices,
    slot_seeds,
)
from hunting_env.model.dynamics import THETA, V
from hunting_env.model.prey import AGENT, RegistryWatch
from hunting_env.model.relative import Relative
from hunting_env.model.reward import prey_reward
from hunting_env.model.sim import (
    HuntingState,
    Measurement,
    draw_initial_state,
    is_captured,
    measure,
)
from hunting_env.observe.extension import extend, version_1_params
from hunting_env.observe.observation import OBS_DIM, obs_fields, observation_bounds
from hunting_env.observe.prey_observation import observe_prey, prey_observation_bounds
from hunting_env.observe.sensing import Sensing
from hunting_env.observe.state_vector import global_state, global_state_bounds
from hunting_env.observe.world_observation import has_world_fields, observe_world, sensed_fields

BACKENDS = ("auto", "numpy", "numba")
"""``numpy``: the reference path; ``numba``: the compiled kernel (``compiled_step.py``, the ``fast``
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
        reuse_outputs: the compiled step writes into two sets of arrays in turn, so that a
            step's arrays (its state, observations, rewards) are overwritten two steps later
            even where the caller still holds them: for a caller that copies what it keeps,
            such as the PettingZoo environment. Without it, a step writes into the arrays of
            the step before last only where nothing else holds any of them, and into fresh
            ones otherwise.
    """

    def __init__(
        self,
        cfg: HuntingConfig,
        num_envs: int = 1,
        autoreset: bool = False,
        seed: int | Sequence[int | None] | None = None,
        backend: str = "auto",
        reuse_outputs: bool = False,
    ) -> None:
        if backend not in BACKENDS:
            raise ValueError(f"backend={backend!r} is invalid; allowed: {list(BACKENDS)}")
        if backend == "numba" and not compiled_step.AVAILABLE:
            raise ValueError("backend='numba' needs numba: pip install 'hunting-env[fast]'")
        if backend == "auto":
            backend = "numba" if compiled_step.AVAILABLE else "numpy"
        self.backend = backend
        self._step = compiled_step.compiled_step if backend == "numba" else numpy_step
        check_num_envs(num_envs, MAX_NUM_ENVS)
        self.num_envs = int(num_envs)
        self.autoreset = autoreset
        self.reuse_outputs = bool(reuse_outputs)
        self._output_sets: list = [None, None]  # what reuse_outputs writes into, in turn
        self.obs_low, self.obs_high = observation_bounds(cfg)
        self._sensing: Sensing | None = None
        self._configure(cfg)
        self.prey_is_agent = cfg.prey_mode == AGENT
        """Whether the prey is an agent: :meth:`step` then needs ``prey_actions``."""
        self._prey_obs: np.ndarray | None = None
        self._prey_bounds = prey_observation_bounds(cfg)
        self._no_prey_actions = np.zeros((self.num_envs, 2))  # what a scripted prey's step reads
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
        check_reconfiguration(self.cfg, cfg)
        self._configure(cfg)

    def _configure(self, cfg: HuntingConfig) -> None:
        self._registry = RegistryWatch(cfg.prey_mode)  # the behaviours its codes name
        self.cfg = cfg
        # both steps write the version-0 fields and the sensed world; extend() adds the rest
        low, high = (np.ascontiguousarray(bound[:OBS_DIM]) for bound in observation_bounds(cfg))
        packed, limits = compiled_step.kernel_params(cfg), np.array(cfg.body_limits)
        self._step_params = StepParams(cfg, packed, limits, low, high, sensed_fields(cfg))
        self._world_fields = has_world_fields(cfg)
        # version 1's fields in the compiled loop (numba), their parameters packed once
        numba_v1 = self.backend == "numba" and cfg.obs_version == 1
        self._v1_params = version_1_params(cfg) if numba_v1 else None
        previous, self._sensing = self._sensing, None
        if cfg.has_sensing:
            self._sensing = Sensing(
                cfg, self.num_envs, obs_fields(cfg), self.obs_low, self.obs_high,
                compiled=self.backend == "numba",
            )  # fmt: skip
            if previous is not None:  # the running episodes keep what they sensed
                self._sensing.keep_memory_of(previous)
            elif getattr(self, "_obs", None) is not None:  # sensing switched on mid-episode
                self._sensing.start_from(self._obs, self.state.noise_key)

    def use_generators(self, generators: Sequence[np.random.Generator]) -> None:
        """Draw each slot's episodes from the given generators (e.g. Gymnasium's ``np_random``)."""
        if len(generators) != self.num_envs:
            raise ValueError(f"got {len(generators)} generators for {self.num_envs} episodes")
        self._generators = list(generators)

    def reset(self, indices: np.ndarray | None = None) -> np.ndarray:
        """Start new episodes in the slots ``indices`` (all when ``None``); returns the
        observations ``(B, n, obs_dim(cfg))`` of every slot."""
        self._registry.check()
        if indices is None or self.state is None:
            indices = np.arange(self.num_envs)
            fresh = draw_initial_state(self.cfg, self._generators, indices)
            self.state = fresh
            self._first_capture[:] = -1
        else:
            indices = slot_indices(indices, self.num_envs)
            bad = indices[(indices < 0) | (indices >= self.num_envs)]
            if bad.size:
                raise ValueError(
                    f"reset(indices=...) names slots {bad.tolist()}; "
                    f"allowed: 0..{self.num_envs - 1}"
                )
            if indices.size:
                fresh = draw_initial_state(self.cfg, self._generators, indices)
                self.state = HuntingState(
                    *(_replace_rows(old, new, indices) for old, new in zip(self.state, fresh))
                )
                self._first_capture[indices] = -1
        self._set_measurement(measure(self.state, self.cfg))
        captured = is_captured(self.state, self.cfg)
        fresh_infos = episode_infos(self.state, self._meas, captured, self._first_capture, self.cfg)
        if self._episode_infos and len(indices) < self.num_envs:
            # the other episodes keep the infos their own step wrote, on either backend
            fresh_infos = tuple(
                _replace_rows(old, new[indices], indices)
                for old, new in zip(self._episode_infos, fresh_infos)
            )
        self._episode_infos = fresh_infos
        self._obs = self._extend(observe_v0(self.state, self._meas, self._step_params))
        if self._sensing is not None:
            self._obs = self._sensing.reset(self._obs, self.state.noise_key, indices)
        self._observe_prey()
        return _read_only(self._obs)

    def _set_measurement(self, meas: Measurement) -> None:
        self._meas = meas
        self._err = np.stack([meas.err_r, meas.err_beta])

    def _extend(self, obs: np.ndarray, world: np.ndarray | None = None) -> np.ndarray:
        """The configured observation from the version-0 fields of the current state, and
        the sensed world fields (computed here when the compiled step has not)."""
        if self.cfg.obs_version == 0 and not self._world_fields:
            return obs
        state = self.state
        if world is None and self._world_fields:
            world = observe_world(state.pursuers, state.obstacles, self.cfg)
        speeds, heading = state.pursuers[..., V], state.prey[:, THETA]
        turn = state.controls[:, -1, 1]
        return extend(
            obs, self.measurement, speeds, heading, turn, self.cfg, world, self._v1_params
        )

    def _observe_prey(self) -> None:
        if self.prey_is_agent:
            state, rel, bounds = self.state, self.measurement.rel, self._prey_bounds
            turn = state.controls[:, -1, 1]
            self._prey_obs = observe_prey(
                state.bodies, turn, rel, self.cfg, bounds, state.obstacles
            )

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
        otherwise; each is clipped to ``[-1, 1]`` and scaled by ``prey_omega_max``. With
        ``prey_action="turn_and_speed"`` they are ``(B, 2)``: the normalised acceleration
        (scaled by ``prey_a_max``) and turn rate.

        ``with_infos=False`` leaves ``BatchStep.infos`` ``None`` (without auto-reset), for a
        caller that reads :meth:`info_values` instead.

        The capture bonus is paid on the step the hold time is first completed; with
        ``terminate_on_capture=False`` the episode goes on and the bonus is not paid again
        until the ring has been broken and formed anew. Out-of-range actions are clipped to
        ``[-1, 1]``. A wrong shape raises ``ValueError`` here, on both backends; the finer
        checks (NaN, dtype) are the API layers' job, since they know the agents' names.
        """
        if self.state is None:
            raise RuntimeError("step() called before reset(): call reset() first")
        self._registry.check()
        cfg = self.cfg
        actions = np.asarray(actions)
        expected = (self.num_envs, cfg.n_pursuers, 2)
        if actions.shape != expected:
            raise ValueError(f"actions have shape {actions.shape}; allowed: {expected}")
        prey_actions = prey_action_batch(prey_actions, self.num_envs, cfg)
        prey_actions = self._no_prey_actions if prey_actions is None else prey_actions
        self.state, out = self._step(
            self.state, self._first_capture, actions, prey_actions, self._step_params,
            self._spare_outputs(),
        )  # fmt: skip
        self._output_sets = [self._output_sets[1], out]  # the step after next may write it
        self._meas = None  # built from these when read (most steps never read it)
        self._rel, self._err = out.rel.transpose(1, 0, 2), out.err
        self._episode_infos = (out.formation_error, out.captured, out.success, out.time)
        rewards, terminated, truncated = out.rewards, out.terminated, out.truncated
        world = out.world if self._step_params.sensed else None
        obs = self._obs = self._extend(out.obs, world)
        if self._sensing is not None:
            obs = self._obs = self._sensing.step(obs, self.state, actions)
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
        if not self.reuse_outputs:
            obs = _read_only(obs)  # the core's own buffer: global_state() reads it
        prey_obs = None if prey_obs is None else _read_only(prey_obs)
        return BatchStep(
            obs, rewards, terminated, truncated, infos, final_obs, final_infos,
            prey_obs, prey_rewards, final_prey_obs,
        )  # fmt: skip

    def _spare_outputs(self):
        """The arrays of the step before last for this step to write into: always with
        ``reuse_outputs``, else only where no caller holds any of them (``StepOutputs.unheld``:
        a kept observation, state or view is never written again). A caller that keeps
        nothing then steps without allocating, and without the page faults of fresh arrays."""
        spare = self._output_sets[0]
        if spare is None or self.reuse_outputs:
            return spare
        if not spare.unheld():
            return None
        spare.obs.flags.writeable = True  # made read-only when it was returned
        return spare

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
        infos["collisions"] = self.state.contacts.astype(np.int64)
        for key, values in zip(EPISODE_INFO_KEYS, self._episode_infos):
            infos[key] = values.copy()
        return {key: infos[key] for key in INFO_KEYS}

    def info_values(self, index: int) -> tuple[list[float], list[float], list[int], dict]:
        """The :meth:`infos` of episode ``index`` as Python values: each pursuer's distance
        error, bearing error and collisions (``outputs.PURSUER_INFO_KEYS``), and the episode's
        own values (the other keys)."""
        distances, bearings = self._err[:, index].tolist()
        collisions = [int(c) for c in self.state.contacts[index].tolist()]
        shared = {
            key: values.item(index) for key, values in zip(EPISODE_INFO_KEYS, self._episode_infos)
        }
        return distances, bearings, collisions, shared

    def episode_success(self) -> np.ndarray:
        """``(B,)`` bool: whether each episode's prey has been captured (the ``is_success``
        info), without copying the other infos."""
        return self._episode_infos[2]

    def observations(self) -> np.ndarray:
        """The current observations ``(B, n, obs_dim(cfg))``: the core's own array, read-only
        (copy it to change it)."""
        return _read_only(self._obs)

    def prey_observations(self) -> np.ndarray:
        """The prey's current observations ``(B, prey_obs_dim(n))`` (``prey_mode="agent"``)."""
        if not self.prey_is_agent:
            raise RuntimeError(
                f"the prey is scripted (prey_mode={self.cfg.prey_mode!r}); it observes only "
                "with prey_mode='agent'"
            )
        if self._prey_obs is None:
            raise RuntimeError("no prey observation before reset()")
        return _read_only(self._prey_obs)

    def prey_observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of :meth:`prey_observations`, ``(prey_obs_dim(n),)`` each."""
        low, high = self._prey_bounds
        return low.copy(), high.copy()

    def global_state(self) -> np.ndarray:
        """``(B, state size)`` float32 for centralised critics (``state_vector.py``): every
        pursuer's observation, the prey's turn rate over its bound, and the communication
        graph where it is not all-to-all."""
        state = self.state
        return global_state(self._obs, state.bodies, state.controls[:, -1, 1], self.cfg)

    def global_state_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of :meth:`global_state`, one ``(state size,)`` array each."""
        return global_state_bounds(self.obs_low, self.obs_high, self.cfg)


def _read_only(array: np.ndarray) -> np.ndarray:
    """``array``, made read-only in place: the core never writes an observation once made
    (every step makes new ones), so no view is needed to protect it."""
    array.flags.writeable = False
    return array


def _replace_rows(old: np.ndarray, new: np.ndarray, rows: np.ndarray) -> np.ndarray:
    out = old.copy()
    out[rows] = new
    return out


__all__ = ["INFO_KEYS", "OBS_DIM", "BatchStep", "BatchedHunting"]
