"""A trained SB3 run as a batched policy, like the scripted baselines."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np

from hunting_env.baselines.decode import check_observations
from hunting_env.core.validation import batch_actions
from hunting_env.observe.prey_observation import WORLD_THREAT_FIELDS
from hunting_env.training.backends.sb3.algorithms import RECURRENT, SB3_ALGORITHMS, algorithm_class
from hunting_env.training.runs.episode_memory import EpisodeMemory
from hunting_env.training.runs.record import (
    EXPORTED_ACTOR_BACKENDS,
    CheckpointError,
    check_model_inputs,
    read_record,
    run_files,
)

INFERENCE_ONLY = {"learning_rate": 0.0, "lr_schedule": lambda _: 0.0, "clip_range": lambda _: 0.0}
"""What ``LearnedPolicy`` substitutes for a run's training schedules when it loads the model."""


def load_run(run: str | Path, deterministic: bool = True):
    """A training run's policy, whichever backend wrote it: ``LearnedPolicy`` for SB3's runs,
    ``backends.torchrl.models.TorchRLPolicy`` for MAPPO and IPPO (``train --backend torchrl``),
    ``backends.benchmarl.policy.BenchMARLPolicy`` for BenchMARL's (``backends/benchmarl/task.py``),
    RLlib's (``backends/rllib/train.py``) and the TorchRL tutorial's
    (``examples/torchrl_mappo.py``), whose actors are exported in one format
    (``EXPORTED_ACTOR_BACKENDS``; their actions are always their deterministic ones)."""
    record, _ = run_files(Path(run), "run.json")
    backend = read_record(record).backend
    if backend == "torchrl":
        from hunting_env.training.backends.torchrl.models import TorchRLPolicy

        return TorchRLPolicy(run, deterministic)
    if backend in EXPORTED_ACTOR_BACKENDS:
        from hunting_env.training.backends.benchmarl.policy import BenchMARLPolicy

        return BenchMARLPolicy(run)
    return LearnedPolicy(run, deterministic)


class LearnedPolicy:
    """Observations ``(..., d)`` to normalised actions ``(..., 2)`` with a trained model; for
    a prey's run (``train --side prey``, :attr:`side` ``"prey"``), the prey's observations
    ``(..., 2 + 7 n)`` to its turn rates ``(..., 1)``.

    ``d`` is the size of the observation version the run was trained on (:attr:`obs_version`,
    from its ``run.json``); evaluation builds its tasks with that version.

    A ``recurrent_ppo`` run remembers: its LSTM's state is kept for each row of the batch it
    plays (the leading axis being the episode), and :meth:`episodes_started` (called by every
    rollout of the package, ``baselines.memory``) makes it forget the episodes that start anew.

    Args:
        run: a run folder written by ``hunting_env.training.train`` (``model.zip``,
            ``vecnormalize.pkl``, ``run.json``).
        deterministic: act with the policy's mean action.
    """

    def __init__(self, run: str | Path, deterministic: bool = True) -> None:
        self.run = Path(run)
        record_path, model_path = run_files(self.run, "model.zip")
        record = read_record(record_path)
        self.record = record.raw
        if record.algo not in SB3_ALGORITHMS:
            raise CheckpointError(
                f"{record_path} names algorithm {record.algo!r}; allowed: "
                f"{', '.join(SB3_ALGORITHMS)}"
            )
        algo_class = algorithm_class(record.algo)
        self.recurrent = record.algo in RECURRENT
        """Whether the policy remembers (an LSTM): it then has :meth:`episodes_started`."""
        if self.recurrent:  # what rollouts call at every episode start (baselines.memory)
            self._memory = EpisodeMemory()
            self.episodes_started = self._memory.episodes_started
        try:
            # Playing needs no schedules: runs saved by other versions pickle them under
            # module names that may not exist here (``training.hyperparams`` before 0.3).
            self.model = algo_class.load(model_path, device="cpu", custom_objects=INFERENCE_ONLY)
        except Exception as exc:  # a truncated or foreign zip fails in many ways inside SB3
            raise CheckpointError(f"{model_path} cannot be loaded: {exc}") from None
        self.obs_size = int(np.prod(self.model.observation_space.shape))
        self.action_size = int(np.prod(self.model.action_space.shape))
        self.deterministic = deterministic
        self.name = record.scenario + "/" + self.run.name
        self.side = record.side
        """Who the run trained: ``pursuers`` or ``prey``."""
        self.obs_version = record.obs_version
        self.observation_settings = record.observation_settings
        """The run's ``HuntingConfig`` fields that shape the observation, for the tasks it plays."""
        self.observation_fields = record.observation_fields
        """The names of the fields the pursuers' policy reads, in order (``None`` for a prey)."""
        self.prey_settings = record.prey_settings
        """A prey's run: the prey observation and action it trained with, for the tasks it
        plays (``prey_observation.prey_observed_by``; ``None`` for a team)."""
        check_model_inputs(record, self.obs_size)
        self.normalizer = self._load_normalizer()

    def _load_normalizer(self):
        """The run's ``VecNormalize`` statistics, checked against the model (every run that
        ``hunting_env.training.train`` writes has them, whether or not it normalises
        observations)."""
        stats = self.run / "vecnormalize.pkl"
        if not stats.is_file():
            raise CheckpointError(
                f"{stats} does not exist: without its statistics the run cannot be replayed"
            )
        try:
            with stats.open("rb") as handle:
                normalizer = pickle.load(handle)
        except Exception as exc:
            raise CheckpointError(f"{stats} cannot be loaded: {exc}") from None
        from stable_baselines3.common.vec_env import VecNormalize

        if not isinstance(normalizer, VecNormalize):
            raise CheckpointError(
                f"{stats} holds a {type(normalizer).__name__}, not VecNormalize statistics"
            )
        # vars(): a saved VecNormalize has no venv, and its attribute lookup recurses on misses
        mean = getattr(vars(normalizer).get("obs_rms"), "mean", None)
        if normalizer.norm_obs and np.shape(mean) != (self.obs_size,):
            raise CheckpointError(
                f"{stats} has statistics for observations of shape {np.shape(mean)}; the model "
                f"takes ({self.obs_size},)"
            )
        return normalizer

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        if self.side == "prey":
            obs = batch_actions(obs, np.shape(obs), "prey observations").astype(np.float32)
            if obs.shape[-1] == self.obs_size + len(WORLD_THREAT_FIELDS):
                # a prey trained without the world's fields plays it blind: they come last
                obs = obs[..., : self.obs_size]
        else:
            obs = check_observations(obs, sizes={self.obs_size}).astype(np.float32)
        if obs.shape[-1] != self.obs_size and self.side == "prey":
            trained = f"with prey_obs_version={self.prey_settings['prey_obs_version']}"
            if self.prey_settings["prey_obs_version"] == 0:
                trained = f"against {(self.obs_size - 2) // 7} pursuers"
            raise ValueError(
                f"{self.run} is a prey trained {trained} (observations of size "
                f"{self.obs_size}); got {obs.shape[-1]}"
            )
        if obs.shape[-1] != self.obs_size:
            raise ValueError(
                f"{self.run} was trained on observations of size {self.obs_size} (observation "
                f"version {self.obs_version}); got {obs.shape[-1]}: make the task with "
                f"obs_version={self.obs_version}"
            )
        flat = obs.reshape(-1, obs.shape[-1])
        if self.normalizer.norm_obs:
            flat = self.normalizer.normalize_obs(flat)
        if self.recurrent:
            state, starts = self._memory.before(obs.shape[:-1])
            actions, state = self.model.predict(
                flat, state=state, episode_start=starts, deterministic=self.deterministic
            )
            self._memory.after(state)
        else:
            actions, _ = self.model.predict(flat, deterministic=self.deterministic)
        actions = np.clip(actions, -1.0, 1.0).astype(np.float32)
        return actions.reshape(obs.shape[:-1] + (self.action_size,))
