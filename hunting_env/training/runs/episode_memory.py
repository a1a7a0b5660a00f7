"""The memory of a recurrent policy over a batch of episodes: its network's state, and which
episodes start anew at the next call (``baselines.memory``'s protocol)."""

from __future__ import annotations

import numpy as np


class EpisodeMemory:
    """An LSTM's state for the rows of a batch of episodes.

    A call sees observations ``(B, ..., d)``: ``B`` episodes, each with the rows of its
    pursuers (or one row, the prey's). :meth:`episodes_started` marks episodes that start
    anew; :meth:`before` gives the state and the per-row starts for the next call. A batch of
    another shape is a new rollout, in which every episode starts.
    """

    def __init__(self) -> None:
        self.state = None
        self.shape: tuple[int, ...] | None = None
        self.pending: np.ndarray | None = None

    def episodes_started(self, starts: np.ndarray) -> None:
        """``starts (B,)`` bool: the episodes whose next observation is their first."""
        starts = np.asarray(starts, dtype=bool).reshape(-1)
        if self.pending is not None and self.pending.shape == starts.shape:
            starts = starts | self.pending
        self.pending = starts

    def before(self, shape: tuple[int, ...]):
        """``(state, starts per row)`` for a call on observations of leading shape ``shape``."""
        episodes = shape[0]
        if self.pending is not None and self.pending.size not in (1, episodes):
            raise ValueError(
                f"episodes_started was given {self.pending.size} episodes; the policy is "
                f"playing {episodes}"
            )
        if shape != self.shape:  # a new batch: every episode starts
            self.shape, self.state = shape, None
            starts = np.ones(episodes, dtype=bool)
        elif self.pending is None:
            starts = np.zeros(episodes, dtype=bool)
        else:
            starts = np.broadcast_to(self.pending, (episodes,))
        self.pending = None
        return self.state, np.repeat(starts, int(np.prod(shape[1:], dtype=np.int64)))

    def after(self, state) -> None:
        """Keep the network's state after a call."""
        self.state = state
