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

SENSOR_NOISE: dict[str, float] = {
    "ERR_R": 0.02,  # 0.2 m at r0 = 10 m
    "ERR_BETA": 0.01,  # 0.03 rad
    "ERR_BETA_SIN": 0.03,
    "ERR_BETA_COS": 0.03,
    "RANGE_RATE": 0.02,  # 0.6 m/s at the default speed scale of 30 m/s
    "TANGENTIAL_RATE": 0.02,
    "SPEED": 0.01,  # 0.2 m/s
    "HEADING_SIN": 0.03,
    "HEADING_COS": 0.03,
    "TEAM_ERR_R": 0.02,
    "TEAM_ERR_BETA": 0.01,
    # version 1's fields, as noisy as the quantities they are made of
    "PREY_TURN_RATE": 0.02,
    "PREY_HEADING_SIN": 0.03,
    "PREY_HEADING_COS": 0.03,
    "FINE_ERR_R": 0.1,  # tanh(e_r / 2 tol_r) near 0: 0.2 m of e_r over 2 m
    "FINE_ERR_BETA": 0.15,  # 0.03 rad of e_beta over 2 tol_beta = 0.2 rad
    "CROSS_VELOCITY": 0.01,
    "ALONG_VELOCITY": 0.01,
}
"""The ``noisy_sensing`` scenario's standard deviations, in each field's normalised units: every
measured field of both observation versions (a version-0 task observes, and noises, the first
eleven; ``INV_TEAM_SIZE`` is known, not measured)."""

WORLD_SCENARIOS: dict[str, dict[str, Any]] = {
    "obstacles": {
        "prey_mode": "reactive",
        "obstacle_count": 8,
        "robot_radius": 0.5,
        "obs_obstacles": 3,
    },
    "arena": {"prey_mode": "reactive", "arena_half_width": 150.0, "robot_radius": 0.5},
    "noisy_sensing": {"prey_mode": "reactive", "sensing_noise": SENSOR_NOISE},
    "delayed": {"prey_mode": "reactive", "sensing_delay": 3, "sensing_dropout": 0.2},
    "ring_comm": {"prey_mode": "reactive", "n_pursuers": 6, "comm_graph": "ring"},
    "mixed_team": {
        "prey_mode": "reactive",
        "n_pursuers": 4,
        "a_max": (10.0, 10.0, 6.0, 6.0),
        "omega_max": (3.0, 3.0, 2.0, 2.0),
        "v_max": (20.0, 20.0, 15.0, 15.0),
    },
}
"""The real world's scenarios against the reactive prey (docs/model.md, "The world",
"Sensing", "Communication", "Mixed teams"): 8 obstacles; a 300 m square arena; noisy sensors;
measurements 0.3 s old, a fifth of them lost; a ring of six that hears only its neighbours; two
fast and two slow robots."""
SCENARIOS.update(WORLD_SCENARIOS)
