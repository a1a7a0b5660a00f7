"""The reach bound on a ring around a faster prey, against brute force, and the adversary
suite's tasks, each within it, played by name from the command line."""

import math

import numpy as np
import pytest

from hunting_env import HuntingConfig
from hunting_env.cli import main as cli
from hunting_env.model.reach import ring_hold_speed_bound, tolerance_diameter
from hunting_env.training.evaluate import ADVERSARY_TASKS, SUITES, task_config


def test_the_tolerance_diameter_is_the_regions_widest_chord():
    cfg = HuntingConfig()
    r = np.linspace(cfg.r0 - cfg.capture_tol_r, cfg.r0 + cfg.capture_tol_r, 41)
    beta = np.linspace(-cfg.capture_tol_beta, cfg.capture_tol_beta, 41)
    points = np.stack(np.meshgrid(r, beta), -1).reshape(-1, 2)
    xy = np.stack([points[:, 0] * np.cos(points[:, 1]), points[:, 0] * np.sin(points[:, 1])], -1)
    widest = np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1)).max()
    assert tolerance_diameter(cfg) == pytest.approx(widest, rel=1e-9)


def test_the_bound_is_where_the_shortest_prey_path_outruns_the_region():
    cfg = HuntingConfig()
    span, omega, v_team = 1.0, cfg.prey_omega_max, cfg.v_max
    bound = ring_hold_speed_bound(cfg)
    assert bound == pytest.approx(23.80, abs=0.01)
    # turning at the bound the whole span: the prey's path along its heading at mid-span
    t = np.linspace(-span / 2, span / 2, 200_001)
    along = np.trapezoid(np.cos(omega * t), t)
    assert bound * along - v_team * span == pytest.approx(tolerance_diameter(cfg), rel=1e-6)
    # any other turning (here: the bound for half the span, then straight) goes farther
    other = np.trapezoid(np.cos(omega * np.minimum(np.abs(t), 0.25)), t)
    assert other > along
    assert ring_hold_speed_bound(cfg.replace(capture_hold_time=0.0)) == math.inf
    assert ring_hold_speed_bound(cfg.replace(v_max=25.0)) > bound  # a faster team reaches more


def test_every_adversary_task_is_within_reach_and_faster_than_the_team():
    assert SUITES["adversary"] == tuple(ADVERSARY_TASKS) and len(ADVERSARY_TASKS) == 6
    for task in ADVERSARY_TASKS:
        cfg = task_config(task)
        assert cfg.arena_half_width == 150.0 and cfg.prey_speed >= cfg.v_max
        assert cfg.prey_speed <= ring_hold_speed_bound(cfg), task
    # the default hold is out of reach at 24 m/s: why the faster tasks hold for 0.3 s
    assert ring_hold_speed_bound(task_config("arena").replace(prey_speed=24.0)) < 24.0
    assert task_config("arena+obstacles prey 26 m/s, 0.3 s hold").obstacle_count == 8


def test_the_adversary_suite_is_evaluated_from_the_command_line(tmp_path):
    argv = ["evaluate", "--suite", "adversary", "--policy", "cooperative", "--episodes", "2"]
    assert cli([*argv, "--set", "max_cycles=30", "--out", str(tmp_path)]) == 0
    table = (tmp_path / "results.md").read_text()
    for task in ADVERSARY_TASKS:
        assert f"| {task} | cooperative |" in table
