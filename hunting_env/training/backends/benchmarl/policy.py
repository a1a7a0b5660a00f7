"""A BenchMARL run's policy, playable without BenchMARL: the actor's MLP with its weights.

BenchMARL 1.5.2 lives in a virtual environment of its own (docs/marl.md, "BenchMARL"), so a run
trained there (``hunting_env/training/backends/benchmarl/task.py``) also writes its actor as plain
torch weights, ``model.pt``, which :class:`BenchMARLPolicy` reads in any environment with torch: the
benchmark and the evaluation play it like any other run (``hunting-env benchmark --learned``).

MAPPO's and IPPO's actor in BenchMARL is one MLP shared by the pursuers (observation to the
location and scale of a Gaussian, two each). BenchMARL squashes the Gaussian by tanh into
``[-1, 1]`` unless told not to (``use_tanh_normal``), when the environment clips its actions; the
deterministic action, the one BenchMARL evaluates with, is then the tanh of the location, or the
location clipped (the record's ``network["squash"]``: ``"tanh"`` or ``"clip"``).

RLlib's PPO runs (``backends/rllib/train.py``, ``backends/rllib/actor.py``) export their actor in
this format too (:func:`hunting_env.training.runs.weights.actor_mlp`), with the squash ``"clip"``,
and play through the same class.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from hunting_env.training.runs.record import (
    CheckpointError,
    check_model_inputs,
    read_record,
    run_files,
)
from hunting_env.training.runs.weights import (
    ACTIVATIONS,
    SQUASHES,
    actor_mlp,
    choice,
    layer_widths,
    load_actor,
    positive_integer,
    run_observations,
)


class BenchMARLPolicy:
    """A BenchMARL MAPPO or IPPO run (or an RLlib PPO run) as a batched policy: observations
    ``(..., d)`` to the actor's deterministic normalised actions ``(..., 2)``. The actor acts on
    one pursuer's own observation, so the policy plays any team size.

    Args:
        run: a run folder with ``model.pt`` (``{"actor": state_dict}``) and ``run.json``.
    """

    side = "pursuers"

    def __init__(self, run: str | Path) -> None:
        self.run = Path(run)
        record_path, _ = run_files(self.run, "run.json")
        record = read_record(record_path)
        self.record = record.raw
        if self.record.get("network", ...) is None:
            raise CheckpointError(
                f"{record_path}: this {record.algo} run has no exported actor; MAPPO's, IPPO's "
                "and MASAC's runs play outside BenchMARL"
            )
        _, model_path = run_files(self.run, "model.pt")
        network = self.record.get("network")
        if not isinstance(network, dict):
            raise CheckpointError(
                f"{record_path} is not a BenchMARL run record: 'network' is {network!r}; "
                "expected an object"
            )
        where = f"{record_path}: network."
        self.obs_size = positive_integer(self.record.get("obs_size"), f"{record_path}: obs_size")
        layer_widths(network.get("num_cells"), where + "num_cells")
        choice(network.get("activation"), ACTIVATIONS, where + "activation")
        self.squash = SQUASHES[choice(network.get("squash", "tanh"), SQUASHES, where + "squash")]
        self.network = actor_mlp(self.obs_size, network)
        check_model_inputs(record, self.obs_size)
        load_actor(self.network, model_path)
        self.algo = record.algo
        self.name = f"{record.scenario}/{self.run.name}"
        self.obs_version = record.obs_version
        self.observation_settings = record.observation_settings
        self.observation_fields = record.observation_fields

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        obs = run_observations(obs, self.obs_size, self.run, self.obs_version)
        with torch.no_grad():
            location = self.network(torch.from_numpy(obs))[..., :2]
        return self.squash(location).numpy()


__all__ = ["BenchMARLPolicy", "actor_mlp"]
