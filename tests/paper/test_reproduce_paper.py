"""The reproduction script runs end to end and its capture time is the environment's."""

import json
import subprocess
import sys

import numpy as np
import pytest

from hunting_env import HuntingConfig
from hunting_env.baselines.lyapunov import CooperativeLyapunovPolicy
from hunting_env.paper.episodes import record_episode, settling_time
from hunting_env.paper.reproduce import VARIANTS, Args, metrics, run_case

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)


def test_script_writes_figures_and_tables(tmp_path):
    out = tmp_path / "paper"
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "hunting_env.paper.reproduce",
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
    assert "| A | cooperative | paper |" in result.stdout
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert len(pngs) == 12 and "fig3_case_a_trajectories.png" in pngs
    assert "case_a_nearest_trajectories.png" in pngs and "case_b_unbounded_errors.png" in pngs
    assert all((out / name).stat().st_size > 5000 for name in pngs)
    data = json.loads((out / "metrics.json").read_text())
    assert [(r["case"], r["law"], r["variant"]) for r in data["rows"]] == [
        (case, law, variant)
        for variant in ("paper", "nearest", "unbounded")
        for case in ("A", "B")
        for law in ("individual", "cooperative")
    ]
    assert "| B | individual | unbounded |" in (out / "metrics.md").read_text()


def test_bad_arguments_are_one_clear_error():
    result = subprocess.run(
        [sys.executable, "-m", "hunting_env.paper.reproduce", "--dt", "0"],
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


def test_capture_uses_the_stated_thresholds_and_goes_on_past_capture():
    loose = run_case("A", "cooperative", Args(dt=0.1, duration=40.0))
    assert loose.captured_at is not None and loose.time[-1] == pytest.approx(40.0)
    strict = run_case("A", "cooperative", Args(dt=0.1, duration=40.0, tol_r=1e-9))
    assert strict.captured_at is None


def test_variants_are_the_papers_slots_the_nearest_slots_and_no_limits():
    args = Args(dt=0.1, duration=30.0)
    paper, nearest, unbounded = (run_case("A", "cooperative", args, v) for v in VARIANTS)
    assert 20.0 < paper.captured_at < 30.0 and nearest.captured_at < 20.0
    assert np.abs(paper.positions - nearest.positions).max() > 5.0
    assert not unbounded.saturated.any() and paper.saturated.any()
