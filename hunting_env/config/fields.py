"""Fields that declare what they allow: each configuration field states its bounds (or its
choices) where it is declared, and :func:`check_fields` checks every field once, in the order
of declaration, with the messages of :mod:`hunting_env.config.checks`.

A bound is a number, the name of an earlier field (``low="start_distance_min"``) or a function
of the configuration (``low=lambda cfg: max(cfg.v_min, 0.0)``); it is worked out when the field
is checked, so the message says the number it stands for. What relates several fields (a fixed
start and the team size, an arena and the random starts) is checked after the fields, in
``checks.check_relations``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from hunting_env.config.checks import require_choice, require_float, require_int, require_limit

Bound = float | str | Callable[[Any], float]


def _value(bound: Bound, cfg: Any) -> float:
    if isinstance(bound, str):
        return getattr(cfg, bound)
    return bound(cfg) if callable(bound) else bound


def integer(default: int, low: int, high: int) -> Any:
    """An integer field in ``[low, high]``."""
    return _declared(default, lambda cfg, name: require_int(cfg, name, low, high))


def number(
    default: float, low: Bound = -math.inf, high: Bound = math.inf, *, above: bool = False
) -> Any:
    """A finite number in ``[low, high]`` (``above``: in ``(low, high]``)."""

    def check(cfg: Any, name: str) -> None:
        require_float(cfg, name, low=_value(low, cfg), high=_value(high, cfg), strict=above)

    return _declared(default, check)


def limit(default: float, low: Bound, high: Bound) -> Any:
    """A pursuer limit in ``(low, high]``: one number for the team or one per pursuer."""
    return _declared(
        default, lambda cfg, name: require_limit(cfg, name, _value(low, cfg), _value(high, cfg))
    )


def choice(default: Any, choices: tuple | list) -> Any:
    """One of ``choices`` (a live list, such as the registered prey behaviours, is read when
    the field is checked)."""
    return _declared(default, lambda cfg, name: require_choice(cfg, name, tuple(choices)))


def free(default: Any) -> Any:
    """A field without a bound of its own (what relates it to others is checked after the
    fields)."""
    return _declared(default, None)


def _declared(default: Any, check: Callable[[Any, str], None] | None) -> Any:
    return dataclasses.field(default=default, metadata={"check": check})


def check_fields(cfg: Any) -> None:
    """Check every field of the dataclass ``cfg`` once, against what it declares; numpy
    scalars count as the numbers they hold (and are stored as them)."""
    for spec in dataclasses.fields(cfg):
        value = getattr(cfg, spec.name)
        if isinstance(value, (np.integer, np.floating, np.bool_)):
            object.__setattr__(cfg, spec.name, value.item())
        check = spec.metadata.get("check")
        if check is not None:
            check(cfg, spec.name)
