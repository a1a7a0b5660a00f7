"""A trained SB3 run as a batched policy, like the scripted baselines."""

from __future__ import annotations

import json
import pickle
from pathlib import Path

import numpy as np

from baselines.decode import check_observations


class CheckpointError(ValueError):
    """A run folder or checkpoint is missing, truncated or not a hunting-env run."""


class LearnedPolicy:
    """Observations ``(..., 12)`` to normalised actions ``(..., 2)`` with a trained model.

    Args:
        run: a run folder written by ``training.train`` (``model.zip``, ``vecnormalize.pkl``,
            ``run.json``).
        deterministic: act with the policy's mean action.
    """

    def __init__(self, run: str | Path, deterministic: bool = True) -> None:
        import stable_baselines3 as sb3

        self.run = Path(run)
        record_path = self.run / "run.json"
        model_path = self.run / "model.zip"
        for path in (record_path, model_path):
            if not path.is_file():
                raise CheckpointError(f"{path} does not exist: {self.run} is not a training run")
        try:
            self.record = json.loads(record_path.read_text())
            algo = self.record["args"]["algo"]
        except (json.JSONDecodeError, KeyError, TypeError) as exc:
            raise CheckpointError(f"{record_path} is not a run record ({exc})") from None
        algo_class = {"ppo": sb3.PPO, "sac": sb3.SAC}.get(algo)
        if algo_class is None:
            raise CheckpointError(f"{record_path} names algorithm {algo!r}; allowed: ppo, sac")
        try:
            self.model = algo_class.load(model_path, device="cpu")
        except Exception as exc:  # a truncated or foreign zip fails in many ways inside SB3
            raise CheckpointError(f"{model_path} cannot be loaded: {exc}") from None
        self.normalizer = None
        stats = self.run / "vecnormalize.pkl"
        if stats.is_file():
            try:
                with stats.open("rb") as handle:
                    self.normalizer = pickle.load(handle)
            except Exception as exc:
                raise CheckpointError(f"{stats} cannot be loaded: {exc}") from None
        self.deterministic = deterministic
        self.name = self.record["args"].get("scenario", "") + "/" + self.run.name

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = check_observations(obs).astype(np.float32)
        flat = obs.reshape(-1, obs.shape[-1])
        if self.normalizer is not None and self.normalizer.norm_obs:
            flat = self.normalizer.normalize_obs(flat)
        actions, _ = self.model.predict(flat, deterministic=self.deterministic)
        return np.clip(actions, -1.0, 1.0).astype(np.float32).reshape(obs.shape[:-1] + (2,))
