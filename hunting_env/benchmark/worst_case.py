"""The leaderboard's worst-case column: each reference's capture against the best-response preys
of the tiers' protocol (``config.tasks.WORST_CASE``), read from the best-response command's
results (``hunting-env evaluate --best-response``) through a file that names, for each method,
its team in those results (``docs/benchmark/worst_case.json``)::

    {"source": "runs/best_response/best_response.json",
     "teams": {"cooperative": "law", "psro": "psro_s1"}}

``source`` is relative to the file. The source's options must be the protocol's (budget, prey
seeds, scenario, episodes, first seed and changes), so a column never mixes two protocols."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from hunting_env.config.tasks import WORST_CASE


class WorstCaseError(ValueError):
    """A worst-case file that cannot be read, or whose source is not the protocol's."""


def _protocol_differences(options: dict[str, Any]) -> list[str]:
    """The protocol's options that ``options`` (a best-response run's) does not match."""
    expected = WORST_CASE.options()
    differ = []
    for key, value in expected.items():
        given = options.get(key)
        if key == "set":
            given, value = sorted(given or []), sorted(value)
        if given != value:
            differ.append(f"{key} {given!r} (the protocol's {value!r})")
    return differ


def load_worst_cases(path: str | Path) -> dict[str, dict[str, Any]]:
    """Method name to its worst case (``worst``: the lowest capture against a best response;
    ``mean``; ``best_responses``: each prey's capture; ``team``: its row in the source)."""
    path = Path(path)
    try:
        mapping = json.loads(path.read_text())
        source = path.parent / mapping["source"]
        measured = json.loads(source.read_text())
        teams = dict(mapping["teams"])
    except (OSError, json.JSONDecodeError, KeyError, TypeError) as exc:
        raise WorstCaseError(
            f"{path}: not a worst-case file ({exc!r}); allowed: "
            '{"source": BEST_RESPONSE_JSON, "teams": {METHOD: TEAM}}'
        ) from None
    differ = _protocol_differences(measured.get("args", {}))
    if differ:
        raise WorstCaseError(f"{source}: not the worst-case protocol: {'; '.join(differ)}")
    rows = {row["team"]: row for row in measured.get("rows", [])}
    unknown = sorted(set(teams.values()) - set(rows))
    if unknown:
        raise WorstCaseError(
            f"{path}: teams {unknown} are not in {source}; allowed: {sorted(rows)}"
        )
    return {
        method: {
            "team": team,
            "worst": float(rows[team]["worst"]),
            "mean": float(rows[team]["mean"]),
            "best_responses": [float(r[0]) for r in rows[team]["best_responses"]],
        }
        for method, team in teams.items()
    }


__all__ = ["WorstCaseError", "load_worst_cases"]
