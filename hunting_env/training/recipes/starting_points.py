"""Where a training run starts: its own last checkpoint (``--resume``) or another run's policy
(``--init``)."""

from __future__ import annotations

import json
from pathlib import Path


def last_checkpoint(run: Path) -> tuple[Path, Path | None] | None:
    """The newest checkpoint of a run folder (model, statistics), or ``None``."""
    models = sorted(
        (run / "checkpoints").glob("rl_model_*_steps.zip"),
        key=lambda p: int(p.stem.split("_")[-2]),
    )
    if not models:
        return None
    steps = models[-1].stem.split("_")[-2]
    stats = run / "checkpoints" / f"rl_model_vecnormalize_{steps}_steps.pkl"
    return models[-1], stats if stats.is_file() else None


def check_starting_point(run: Path, side: str, flag: str = "--init") -> None:
    """``ValueError`` unless ``run`` is a trained run of ``side`` (checked before any training:
    self-play's prey starts only after a round of the team's)."""
    run = Path(run)
    if not (run / "model.zip").is_file():
        raise ValueError(
            f"{flag} {run}: no model.zip there (give a run folder or a shipped policy)"
        )
    record = run / "run.json"
    try:
        args = json.loads(record.read_text()).get("args", {}) if record.is_file() else {}
    except (json.JSONDecodeError, AttributeError):
        raise ValueError(f"{flag} {run}: {record} is not a run record") from None
    their_side = args.get("side", "pursuers")  # runs from before --side trained pursuers
    if their_side != side:
        raise ValueError(f"{flag} {run}: a {their_side} run, and this run trains the {side}")


def start_from(model, run: Path, side: str) -> None:
    """Load the policy (and optimiser state) of the trained run ``run`` into the fresh ``model``
    (``--init``); a ``ValueError`` that names what differs if the run is not the same side or
    its network does not fit this run's."""
    check_starting_point(run, side)
    try:
        model.set_parameters(str(run / "model.zip"), exact_match=True, device="cpu")
    except (RuntimeError, ValueError, KeyError) as exc:
        raise ValueError(
            f"--init {run}: its network does not fit this run's (the observation and action "
            f"sizes and net_arch must match): {str(exc).splitlines()[0]}"
        ) from None
