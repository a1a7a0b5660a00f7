"""The named scenarios: the paper's experiment (section IV) and the randomised tasks.

Each scenario is a mapping of :class:`hunting_env.config.HuntingConfig` field names to values;
``HuntingConfig.from_scenario(name, **changes)`` builds and validates it. How the paper's cases
differ from the paper, and why: docs/model.md, "Where the defaults leave the paper".
"""

from __future__ import annotations

import math
from typing import Any

PAPER_SETUP: dict[str, Any] = {
    "n_pursuers": 3,
    "start": "fixed",
    # Section IV: pursuers at rest at (-30, 40), (0, 50), (50, 0) m, headings 0, 0, pi.
    "initial_pursuers": (
        (-30.0, 40.0, 0.0, 0.0),
        (0.0, 50.0, 0.0, 0.0),
        (50.0, 0.0, math.pi, 0.0),
    ),
    # Prey at the origin, 10 m/s, heading pi/3.
    "initial_prey": (0.0, 0.0, math.pi / 3.0),
    "prey_speed": 10.0,
    # Eq. 1 by pursuer index: phi_i = 2 pi (i - 1) / n, that is 0, 120 and 240 degrees.
    "slot_assignment": "fixed",
    "max_cycles": 600,  # 60 s at dt = 0.1
}

PAPER_UNBOUNDED: dict[str, Any] = {
    "a_max": 1000.0,
    "omega_max": 1000.0,
    "v_min": -1000.0,
    "v_max": 1000.0,
    "prey_omega_max": 1000.0,
}
"""Limits far beyond anything the paper's cases ask for: the paper's model, which has no
acceleration, turn-rate, speed or prey turn bound. Unsaturated, the cooperative law asks at most
about 45 m/s^2, 69 rad/s and 24 m/s there, never a negative speed, and eq. 26's turn rate is at
most ``pi K_omega``. The regularisation of ``B_i`` at ``v_i = 0`` remains (docs/model.md,
"Errors and the laws")."""

SCENARIOS: dict[str, dict[str, Any]] = {
    "paper_case_a": {**PAPER_SETUP, "prey_mode": "straight"},
    "paper_case_b": {**PAPER_SETUP, "prey_mode": "reactive"},
    "paper_case_a_unbounded": {**PAPER_SETUP, **PAPER_UNBOUNDED, "prey_mode": "straight"},
    "paper_case_b_unbounded": {**PAPER_SETUP, **PAPER_UNBOUNDED, "prey_mode": "reactive"},
    "straight": {"prey_mode": "straight"},
    "reactive": {"prey_mode": "reactive"},
    "reactive_noisy": {"prey_mode": "reactive_noisy"},
    "random": {"prey_mode": "random"},
    "mixed": {"prey_mode": "mixed"},
    "fast_prey": {"prey_mode": "reactive_noisy", "prey_speed": 14.0},
    "six_pursuers": {"prey_mode": "reactive", "n_pursuers": 6},
}
"""Named configurations: the paper's two cases (with and without the limits it does not have)
and randomised training/evaluation starts."""
