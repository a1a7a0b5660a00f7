"""Imperfect sensing: noise on each observed field, a measurement delay and lost measurements.

Off by default (``sensing_noise=()``, ``sensing_delay=0``, ``sensing_dropout=0``); then nothing
here runs. Otherwise each pursuer's observation at step ``t`` is made, in this order
(docs/model.md, "Sensing"):

1. **noise**: the exact observation plus a Gaussian of standard deviation ``sigma_f`` on each
   field ``f`` named in ``sensing_noise`` (in the field's own normalised units), kept within the
   field's bounds;
2. **delay**: the noisy observation of step ``t - sensing_delay`` (the first one until then);
3. **dropout**: with probability ``sensing_dropout`` the pursuer's measurement is lost and it
   keeps what it observed at ``t - 1`` (a reset's first observation always arrives);

   with ``sensing_delay_max`` or ``sensing_dropout_max`` above them, each episode draws its
   own delay (uniform over the integers of the range) and dropout chance (uniform) at reset,
   from its noise key (:func:`episode_sensing`): domain randomisation that keeps every
   episode the same alone or in any batch;
4. **past observations**: what the pursuer observed (after steps 1-3) at its last
   ``obs_history`` steps, the step before first, are appended (``PAST_j_<FIELD>``); before an
   episode has that many, the missing ones are its first observation (as Gymnasium's
   ``FrameStackObservation`` pads with the reset's);
5. **remembered actions**: the pursuer's own last ``obs_last_actions`` actions, clipped to
   ``[-1, 1]``, latest first (zeros before the episode's first), are appended exactly.

Every draw is a function of the episode's noise key, the step and the pursuer (``noise.py``),
so an episode senses the same whether it runs alone or in any slot of any batch. The reward,
the capture test and ``infos`` read the true state, never these observations.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hunting_env.model.compiled import AVAILABLE, njit
from hunting_env.model.noise import counter_uniform, counter_uniform_one, named_stream
from hunting_env.observe.observation import measured_fields

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig

_NOISE_STREAMS = (named_stream("sensing_noise_radius"), named_stream("sensing_noise_angle"))
_DROPOUT_STREAM = named_stream("sensing_dropout")
_DELAY_DRAW_STREAM = named_stream("sensing_delay_draw")
_DROPOUT_DRAW_STREAM = named_stream("sensing_dropout_draw")


def episode_sensing(cfg: HuntingConfig, keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each episode's delay ``(B,)`` int64 and dropout chance ``(B,)``, drawn from its noise
    key within ``cfg.sensing_delay_range`` and ``cfg.sensing_dropout_range`` (exactly
    ``sensing_delay`` and ``sensing_dropout`` where a range is off)."""
    zeros = np.zeros(len(keys), dtype=np.int64)
    low, high = cfg.sensing_delay_range
    delays = np.full(len(keys), low, dtype=np.int64)
    if high > low:
        draw = np.floor(counter_uniform(keys, zeros, _DELAY_DRAW_STREAM) * (high - low + 1))
        delays = low + np.minimum(draw.astype(np.int64), high - low)
    low_p, high_p = cfg.sensing_dropout_range
    dropouts = np.full(len(keys), low_p)
    if high_p > low_p:
        dropouts = low_p + counter_uniform(keys, zeros, _DROPOUT_DRAW_STREAM) * (high_p - low_p)
    return delays, dropouts


class Sensing:
    """The sensing of ``num_envs`` episodes of ``cfg``, whose observations have the fields
    ``fields`` and the bounds ``low``, ``high``; it keeps the delay line and what each pursuer
    last observed."""

    def __init__(
        self,
        cfg: HuntingConfig,
        num_envs: int,
        fields: tuple[str, ...],
        low: np.ndarray,
        high: np.ndarray,
        compiled: bool = False,
    ) -> None:
        self.cfg = cfg
        measured = len(measured_fields(cfg))  # the past observations and actions follow
        self.low, self.high = low[:measured], high[:measured]
        self.sigma = np.zeros(measured)
        for name, sigma in cfg.sensing_noise:
            if name in fields:  # a version-1 field's noise waits for a version-1 task
                self.sigma[fields.index(name)] = sigma
        self.noisy_fields = np.flatnonzero(self.sigma > 0.0)
        # without noise, a step is one compiled loop (sense_one) where numba is there
        self.compiled = compiled and AVAILABLE and self.noisy_fields.size == 0
        self.depth = cfg.sensing_delay_range[1] + 1  # the delay line's length
        shape = (self.depth, num_envs, cfg.n_pursuers, measured)
        self._line = np.zeros(shape, dtype=np.float32)  # the last delay + 1 noisy observations
        self._last = np.zeros(shape[1:], dtype=np.float32)  # what each pursuer observed last
        remembered = (num_envs, cfg.n_pursuers, cfg.obs_last_actions, 2)
        self._actions = np.zeros(remembered, dtype=np.float32)  # latest first
        past = (num_envs, cfg.n_pursuers, cfg.obs_history, measured)
        self._history = np.zeros(past, dtype=np.float32)  # what was observed, latest first
        self._delay = np.full(num_envs, cfg.sensing_delay, dtype=np.int64)  # each episode's
        self._dropout = np.full(num_envs, cfg.sensing_dropout)

    def keep_memory_of(self, other: Sensing) -> None:
        """Take over the delay line, the last observations and the remembered actions of
        ``other`` (a reconfigured batch of the same shape)."""
        self._line, self._last, self._actions = other._line, other._last, other._actions
        self._history = other._history
        # the running episodes keep their draws, within this configuration's ranges
        self._delay = np.clip(other._delay, *self.cfg.sensing_delay_range)
        self._dropout = np.clip(other._dropout, *self.cfg.sensing_dropout_range)

    def start_from(self, obs: np.ndarray, keys: np.ndarray) -> None:
        """Take the running episodes' exact observations ``obs (B, n, d)`` as every pursuer's
        last measurement and the whole delay line (sensing switched on mid-episode by
        ``reconfigure``), so that a lost or late measurement holds them, not zeros; the
        episodes' noise keys ``keys (B,)`` draw their delays and dropout chances."""
        self._delay, self._dropout = episode_sensing(self.cfg, keys)
        measured = obs[..., : self._last.shape[-1]]
        self._line[:] = measured
        self._last = measured.astype(np.float32, copy=True)
        self._history[:] = self._last[:, :, None, :]

    def reset(self, obs: np.ndarray, keys: np.ndarray, indices: np.ndarray) -> np.ndarray:
        """The first observations of the episodes in the slots ``indices`` (all when
        ``obs`` covers every slot), from their exact ones ``obs (B, n, d)``."""
        noisy = self._noisy(obs[indices], keys[indices], np.zeros(len(indices), dtype=np.int64))
        self._line[:, indices] = noisy
        self._last[indices] = noisy
        self._history[indices] = noisy[:, :, None, :]
        self._delay[indices], self._dropout[indices] = episode_sensing(self.cfg, keys[indices])
        self._actions[indices] = 0.0
        return self._observed(self._last)

    def step(self, obs: np.ndarray, state, actions: np.ndarray) -> np.ndarray:
        """The observations ``(B, n, d)`` of the new ``sim.HuntingState`` from the exact ones,
        after the pursuers' actions ``(B, n, 2)``."""
        keys, steps = state.noise_key, state.step
        if self.compiled:
            width = self._last.shape[-1] + 2 * self.cfg.obs_last_actions
            out = np.empty(self._last.shape[:2] + (width + self._history[0, 0].size,), np.float32)
            lose = self.cfg.sensing_dropout_range[1] > 0.0
            sense_one(
                self._line, self._last, self._history, self._actions, obs, keys, steps,
                self._delay, self._dropout, lose, np.asarray(actions, dtype=np.float64), out,
            )  # fmt: skip
            return out
        slots = np.arange(obs.shape[0])
        depth = self.depth
        self._line[steps % depth, slots] = self._noisy(obs, keys, steps)
        sensed = self._line[(steps - self._delay) % depth, slots]
        if self.cfg.sensing_dropout_range[1] > 0.0:
            lost = self._uniforms(keys, steps, _DROPOUT_STREAM, 1, np.zeros(1, np.int64))[..., 0]
            lost = lost < self._dropout[:, None]
            sensed = np.where(lost[..., None], self._last, sensed)
        if self.cfg.obs_history:
            self._history = np.roll(self._history, 1, axis=2)
            self._history[:, :, 0] = self._last
        self._last = sensed  # a new array: fancy indexing or np.where made it
        if self.cfg.obs_last_actions:
            self._actions = np.roll(self._actions, 1, axis=2)
            self._actions[:, :, 0] = np.clip(actions, -1.0, 1.0)
        return self._observed(self._last)

    def _observed(self, measured: np.ndarray) -> np.ndarray:
        """The observation: the measured fields, the past observations, the remembered
        actions (``observation.obs_fields``' order)."""
        if not (self.cfg.obs_history or self.cfg.obs_last_actions):
            return measured.copy()
        batch = measured.shape[:2]
        parts = [measured, self._history.reshape(batch + (-1,))]
        parts.append(self._actions.reshape(batch + (-1,)))
        return np.concatenate(parts, axis=-1)

    def _noisy(self, obs: np.ndarray, keys: np.ndarray, steps: np.ndarray) -> np.ndarray:
        if self.noisy_fields.size == 0:
            return obs
        fields = self.noisy_fields
        u_radius = self._uniforms(keys, steps, _NOISE_STREAMS[0], obs.shape[-1], fields)
        u_angle = self._uniforms(keys, steps, _NOISE_STREAMS[1], obs.shape[-1], fields)
        # Box-Muller: one standard normal per (episode, step, pursuer, field)
        gauss = np.sqrt(-2.0 * np.log1p(-u_radius)) * np.cos(2.0 * np.pi * u_angle)
        noisy = obs.astype(np.float64)
        noisy[..., fields] += self.sigma[fields] * gauss
        return np.clip(noisy, self.low, self.high).astype(np.float32)

    def _uniforms(self, keys, steps, stream: int, width: int, columns: np.ndarray):
        """``(B, n, len(columns))`` uniforms of each episode's step and pursuer, for the
        fields ``columns`` of an observation ``width`` fields wide (counted, but not drawn,
        for the others)."""
        n = self.cfg.n_pursuers
        cell = (np.arange(n, dtype=np.int64)[:, None] * width + columns[None, :])[None]
        counters = steps.astype(np.int64)[:, None, None] * (n * width) + cell
        return counter_uniform(keys[:, None, None], counters, stream)


@njit
def sense_one(line, last, history, remembered, obs, keys, steps, delays, dropouts, lose, actions,
              out):  # fmt: skip
    """:meth:`Sensing.step` without noise, every episode in one loop: the delay line ``line``,
    the last measurements ``last``, the past observations ``history`` and the remembered
    actions ``remembered`` are updated in place from the exact observations ``obs (B, n, d)``
    and the actions ``(B, n, 2)``; the observation is written into ``out``. The dropout draws
    are those of the numpy form (the same counters and stream)."""
    depth = line.shape[0]
    batch, n, measured = last.shape
    past, kept = history.shape[2], remembered.shape[2]
    for b in range(batch):
        step = steps[b]
        slot, late = step % depth, (step - delays[b]) % depth
        for i in range(n):
            for f in range(measured):
                line[slot, b, i, f] = obs[b, i, f]
            for j in range(past - 1, 0, -1):
                history[b, i, j, :] = history[b, i, j - 1, :]
            if past > 0:
                history[b, i, 0, :] = last[b, i, :]
            lost = (
                lose and counter_uniform_one(keys[b], step * n + i, _DROPOUT_STREAM) < dropouts[b]
            )
            if not lost:  # a lost measurement keeps what was observed last
                last[b, i, :] = line[late, b, i, :]
            for j in range(kept - 1, 0, -1):
                remembered[b, i, j, :] = remembered[b, i, j - 1, :]
            if kept > 0:
                remembered[b, i, 0, 0] = min(max(actions[b, i, 0], -1.0), 1.0)
                remembered[b, i, 0, 1] = min(max(actions[b, i, 1], -1.0), 1.0)
            out[b, i, :measured] = last[b, i, :]
            at = measured
            for j in range(past):
                out[b, i, at : at + measured] = history[b, i, j, :]
                at += measured
            for j in range(kept):
                out[b, i, at], out[b, i, at + 1] = remembered[b, i, j, 0], remembered[b, i, j, 1]
                at += 2
