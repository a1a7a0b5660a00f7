"""The callbacks of a training run: validation with its wall-clock, and atomic checkpoints."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from stable_baselines3.common.callbacks import CheckpointCallback, EvalCallback

from hunting_env.training.atomic import save_with


class TimedEvalCallback(EvalCallback):
    """SB3's ``EvalCallback`` that also records the wall-clock of each evaluation since the
    start of training (``walltime`` in ``evaluations.npz``), for learning curves over time."""

    def __init__(self, *args, clock_offset: float = 0.0, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.walltimes: list[float] = []
        self._clock_offset = clock_offset
        self._clock_start = time.perf_counter()

    def continue_log(self, up_to: int) -> None:
        """On resume: keep the evaluations already logged up to agent-step ``up_to``."""
        log = Path(f"{self.log_path}.npz")
        if not log.is_file():
            return
        data = np.load(log)
        keep = np.asarray(data["timesteps"]) <= up_to
        self.evaluations_timesteps = list(np.asarray(data["timesteps"])[keep])
        self.evaluations_results = list(np.asarray(data["results"])[keep])
        self.evaluations_length = list(np.asarray(data["ep_lengths"])[keep])
        if "successes" in data:
            self.evaluations_successes = list(np.asarray(data["successes"])[keep])
        if "walltime" in data:
            self.walltimes = list(np.asarray(data["walltime"])[keep])

    def _on_step(self) -> bool:
        evaluations = len(self.evaluations_timesteps)
        result = super()._on_step()
        if len(self.evaluations_timesteps) > evaluations and self.log_path is not None:
            self.walltimes.append(self._clock_offset + time.perf_counter() - self._clock_start)
            np.savez(
                self.log_path,
                timesteps=self.evaluations_timesteps,
                results=self.evaluations_results,
                ep_lengths=self.evaluations_length,
                successes=self.evaluations_successes,
                walltime=self.walltimes,
            )
        return result


class AtomicCheckpoints(CheckpointCallback):
    """SB3's checkpoints (model and normalisation statistics), each written whole or not at all."""

    def _on_step(self) -> bool:
        if self.n_calls % self.save_freq == 0:
            model_path = self._checkpoint_path(extension="zip")
            save_with(self.model.save, model_path)
            env = self.model.get_vec_normalize_env()
            if self.save_vecnormalize and env is not None:
                save_with(env.save, self._checkpoint_path("vecnormalize_", extension="pkl"))
        return True
