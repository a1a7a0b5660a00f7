"""The callbacks of an SB3 training run: validation with its wall-clock, atomic checkpoints and the
tolerance curriculum."""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback, EvalCallback

from hunting_env.training.recipes.curriculum import ToleranceCurriculum
from hunting_env.training.runs.atomic import save_with


class TimedEvalCallback(EvalCallback):
    """SB3's ``EvalCallback`` that also records, in ``evaluations.npz``, the wall-clock of each
    evaluation since the start of training (``walltime``) and, given the scenario of each
    slot of the evaluation environment, the success rate of each scenario
    (``scenario_successes``, one row per evaluation, columns named by ``scenarios``).

    SB3 stores the successes in the order the episodes end, so the scenario of each one is
    taken from the slot that reported it, as it is reported.
    """

    def __init__(
        self,
        *args,
        clock_offset: float = 0.0,
        slot_scenarios: Sequence[str] | None = None,
        **kwargs,
    ) -> None:
        super().__init__(*args, **kwargs)
        self.walltimes: list[float] = []
        self._clock_offset = clock_offset
        self._clock_start = time.perf_counter()
        self.slot_scenarios = list(slot_scenarios) if slot_scenarios is not None else None
        self.scenarios = list(dict.fromkeys(self.slot_scenarios or ()))
        self.scenario_successes: list[list[float]] = []
        self._success_slots: list[int] = []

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
        if "scenario_successes" in data:
            self.scenario_successes = np.asarray(data["scenario_successes"])[keep].tolist()

    def _log_success_callback(self, locals_: dict[str, Any], globals_: dict[str, Any]) -> None:
        reported = len(self._is_success_buffer)
        super()._log_success_callback(locals_, globals_)
        if len(self._is_success_buffer) > reported:
            self._success_slots.append(int(locals_["i"]))

    def scenario_rates(self, successes: Sequence[bool], slots: Sequence[int]) -> list[float]:
        """The success rate of each of :attr:`scenarios`, from successes and the slots that
        reported them."""
        by_scenario: dict[str, list[bool]] = {name: [] for name in self.scenarios}
        for success, slot in zip(successes, slots):
            by_scenario[self.slot_scenarios[slot]].append(bool(success))
        return [
            float(np.mean(values)) if values else float("nan") for values in by_scenario.values()
        ]

    def _on_step(self) -> bool:
        evaluations = len(self.evaluations_timesteps)
        if self.eval_freq > 0 and self.n_calls % self.eval_freq == 0:
            self._success_slots = []  # SB3 empties its success buffer here, too
        result = super()._on_step()
        if len(self.evaluations_timesteps) > evaluations and self.log_path is not None:
            self.walltimes.append(self._clock_offset + time.perf_counter() - self._clock_start)
            logs: dict[str, Any] = {}
            if self.slot_scenarios is not None:
                self.scenario_successes.append(
                    self.scenario_rates(self._is_success_buffer, self._success_slots)
                )
                logs = {"scenarios": self.scenarios, "scenario_successes": self.scenario_successes}
            np.savez(
                self.log_path,
                timesteps=self.evaluations_timesteps,
                results=self.evaluations_results,
                ep_lengths=self.evaluations_length,
                successes=self.evaluations_successes,
                walltime=self.walltimes,
                **logs,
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


class ToleranceCurriculumCallback(BaseCallback):
    """Sets the training env's capture tolerances from :class:`ToleranceCurriculum` before
    every rollout (``HuntingVecEnv.set_attr``, which reaches every episode at its next step).

    Args:
        curriculum: the schedule.
        base: the task's own tolerances, by field name.
    """

    def __init__(self, curriculum: ToleranceCurriculum, base: dict[str, float]) -> None:
        super().__init__()
        self.curriculum = curriculum
        self.base = dict(base)
        self.factor = None

    def _apply(self) -> None:
        factor = self.curriculum.factor(self.model.num_timesteps)
        if factor == self.factor:
            return
        tolerances = self.curriculum.tolerances(self.base, self.model.num_timesteps)
        for name, value in tolerances.items():
            self.training_env.set_attr(name, value)
        self.factor = factor
        self.logger.record("curriculum/tolerance_factor", factor)

    def _on_training_start(self) -> None:
        self._apply()

    def _on_rollout_start(self) -> None:
        self._apply()

    def _on_step(self) -> bool:
        return True
