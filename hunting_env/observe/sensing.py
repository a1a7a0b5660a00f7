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
4. **remembered actions**: the pursuer's own last ``obs_last_actions`` actions, clipped to
   ``[-1, 1]``, latest first (zeros before the episode's first), are appended exactly.

Every draw is a function of the episode's noise key, the step and the pursuer (``noise.py``),
so an episode senses the same whether it runs alone or in any slot of any batch. The reward,
the capture test and ``infos`` read the true state, never these observations.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from hunting_env.model.noise import counter_uniform, named_stream
from hunting_env.observe.observation import measured_fields

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig

_NOISE_STREAMS = (named_stream("sensing_noise_radius"), named_stream("sensing_noise_angle"))
_DROPOUT_STREAM = named_stream("sensing_dropout")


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
    ) -> None:
        self.cfg = cfg
        measured = len(measured_fields(cfg))  # the remembered actions follow them
        self.low, self.high = low[:measured], high[:measured]
        self.sigma = np.zeros(measured)
        for name, sigma in cfg.sensing_noise:
            if name in fields:  # a version-1 field's noise waits for a version-1 task
                self.sigma[fields.index(name)] = sigma
        self.noisy_fields = np.flatnonzero(self.sigma > 0.0)
        shape = (cfg.sensing_delay + 1, num_envs, cfg.n_pursuers, measured)
        self._line = np.zeros(shape, dtype=np.float32)  # the last delay + 1 noisy observations
        self._last = np.zeros(shape[1:], dtype=np.float32)  # what each pursuer observed last
        remembered = (num_envs, cfg.n_pursuers, cfg.obs_last_actions, 2)
        self._actions = np.zeros(remembered, dtype=np.float32)  # latest first

    def keep_memory_of(self, other: Sensing) -> None:
        """Take over the delay line, the last observations and the remembered actions of
        ``other`` (a reconfigured batch of the same shape)."""
        self._line, self._last, self._actions = other._line, other._last, other._actions

    def start_from(self, obs: np.ndarray) -> None:
        """Take the running episodes' exact observations ``obs (B, n, d)`` as every pursuer's
        last measurement and the whole delay line (sensing switched on mid-episode by
        ``reconfigure``), so that a lost or late measurement holds them, not zeros."""
        measured = obs[..., : self._last.shape[-1]]
        self._line[:] = measured
        self._last = measured.astype(np.float32, copy=True)

    def reset(self, obs: np.ndarray, keys: np.ndarray, indices: np.ndarray) -> np.ndarray:
        """The first observations of the episodes in the slots ``indices`` (all when
        ``obs`` covers every slot), from their exact ones ``obs (B, n, d)``."""
        noisy = self._noisy(obs[indices], keys[indices], np.zeros(len(indices), dtype=np.int64))
        self._line[:, indices] = noisy
        self._last[indices] = noisy
        self._actions[indices] = 0.0
        return self._with_actions(self._last)

    def step(self, obs: np.ndarray, state, actions: np.ndarray) -> np.ndarray:
        """The observations ``(B, n, d)`` of the new ``sim.HuntingState`` from the exact ones,
        after the pursuers' actions ``(B, n, 2)``."""
        keys, steps = state.noise_key, state.step
        slots = np.arange(obs.shape[0])
        depth = self.cfg.sensing_delay + 1
        self._line[steps % depth, slots] = self._noisy(obs, keys, steps)
        sensed = self._line[(steps - self.cfg.sensing_delay) % depth, slots]
        if self.cfg.sensing_dropout > 0.0:
            lost = self._uniforms(keys, steps, _DROPOUT_STREAM, 1, np.zeros(1, np.int64))[..., 0]
            lost = lost < self.cfg.sensing_dropout
            sensed = np.where(lost[..., None], self._last, sensed)
        self._last = sensed  # a new array: fancy indexing or np.where made it
        if self.cfg.obs_last_actions:
            self._actions = np.roll(self._actions, 1, axis=2)
            self._actions[:, :, 0] = np.clip(actions, -1.0, 1.0)
        return self._with_actions(self._last)

    def _with_actions(self, measured: np.ndarray) -> np.ndarray:
        if not self.cfg.obs_last_actions:
            return measured.copy()
        remembered = self._actions.reshape(measured.shape[:2] + (-1,))
        return np.concatenate([measured, remembered], axis=-1)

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
