"""The reproduction script runs end to end and its capture time is the environment's."""

import json
import subprocess
import sys

import numpy as np
import pytest

from baselines.episodes import record_episode, settling_time
from baselines.lyapunov import CooperativeLyapunovPolicy
from baselines.reproduce_paper import Args, first_hold_time, metrics, run_case
from hunting_env import HuntingConfig


def test_script_writes_figures_and_tables(tmp_path):
    out = tmp_path / "paper"
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "baselines.reproduce_paper",
            "--out",
            str(out),
            "--dt",
            "0.1",
            "--duration",
            "3",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "| A | cooperative |" in result.stdout
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert len(pngs) == 8 and "fig3_case_a_trajectories.png" in pngs
    assert all((out / name).stat().st_size > 5000 for name in pngs)
    data = json.loads((out / "metrics.json").read_text())
    assert [(r["case"], r["law"]) for r in data["rows"]] == [
        ("A", "individual"),
        ("A", "cooperative"),
        ("B", "individual"),
        ("B", "cooperative"),
    ]
    assert "| B | individual |" in (out / "metrics.md").read_text()


def test_bad_arguments_are_one_clear_error():
    result = subprocess.run(
        [sys.executable, "-m", "baselines.reproduce_paper", "--dt", "0"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2 and "--dt 0.0" in result.stderr


def test_capture_time_from_the_series_equals_the_environments():
    cfg = HuntingConfig.paper_case_a()
    record = record_episode(cfg, CooperativeLyapunovPolicy(cfg))
    assert record.captured_at is not None
    long_run = run_case("A", "cooperative", Args(dt=cfg.dt, duration=40.0))
    assert metrics(long_run, Args(dt=cfg.dt))["capture_time_s"] == pytest.approx(record.captured_at)


def test_settling_and_hold_helpers():
    t = np.arange(6) * 0.5
    inside = np.array([False, True, False, True, True, True])
    assert settling_time(t, inside) == 1.5
    assert settling_time(t, ~inside) is None
    assert first_hold_time(t, inside, hold=1.0) == 2.5
    assert first_hold_time(t, inside, hold=5.0) is None
