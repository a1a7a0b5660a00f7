"""The files of a MAPPO or IPPO run (``backends/torchrl/train.py``): checkpoints for ``--resume``
and the validation log in the SB3 runs' layout."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch


def save_evaluations(trainer, path: Path, scenarios: list[str]) -> None:
    """``evaluations.npz`` in the layout of the SB3 runs'
    (``hunting_env/training/backends/sb3/callbacks.py``)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    log = trainer.evaluations
    np.savez(
        path,
        timesteps=np.asarray(log["timesteps"]),
        successes=np.stack(log["successes"]) if log["successes"] else np.zeros((0, 0)),
        walltime=np.asarray(log["walltime"]),
        scenarios=np.asarray(scenarios),
        scenario_successes=np.asarray(log["scenario_successes"]),
    )


def last_checkpoint(out: Path) -> Path | None:
    """The checkpoint of the most agent-steps in ``out/checkpoints``, or ``None``."""
    paths = sorted((out / "checkpoints").glob("ckpt_*_steps.pt"), key=_checkpoint_steps)
    return paths[-1] if paths else None


def _checkpoint_steps(path: Path) -> int:
    return int(path.stem.split("_")[1])


def save_checkpoint(trainer, out: Path, keep: int) -> Path:
    """``checkpoints/ckpt_<agent-steps>_steps.pt``, keeping the latest ``keep``."""
    folder = out / "checkpoints"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"ckpt_{trainer.agent_steps}_steps.pt"
    partial = path.with_suffix(".part")
    torch.save(trainer.state_dict(), partial)
    partial.replace(path)  # a run killed while saving leaves the last whole checkpoint
    for old in sorted(folder.glob("ckpt_*_steps.pt"), key=_checkpoint_steps)[: -max(keep, 1)]:
        old.unlink()
    return path


__all__ = ["last_checkpoint", "save_checkpoint", "save_evaluations"]
