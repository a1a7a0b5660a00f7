"""The paper's figures 3–8 and a figure of the Lyapunov functions, from episode records."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from baselines.episodes import EpisodeRecord
from baselines.lyapunov import LyapunovGains


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise ImportError("figures need matplotlib: pip install 'hunting-env[plot]'") from exc
    return plt


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    fig.clf()
    return path


def trajectories(record: EpisodeRecord, title: str, path: Path) -> Path:
    """Figs. 3 and 7: the prey's and the pursuers' paths in the plane."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 5))
    n = record.err_r.shape[1]
    for i in range(n):
        ax.plot(*record.positions[:, i].T, label=f"pursuer {i + 1}")
        ax.plot(*record.positions[0, i], "o", color=ax.lines[-1].get_color())
    ax.plot(*record.positions[:, -1].T, "k--", label="prey")
    ax.plot(*record.positions[0, -1], "k^")
    ax.set(xlabel="x (m)", ylabel="y (m)", title=title, aspect="equal")
    ax.legend(fontsize=8)
    return _save(fig, path)


def _two_panels(
    time: np.ndarray,
    top_series: np.ndarray,
    bottom_series: np.ndarray,
    labels: tuple[str, str],
    title: str,
    path: Path,
    zero_line: bool,
) -> Path:
    """Two stacked panels sharing the time axis, one line per pursuer in each."""
    plt = _pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    for i in range(top_series.shape[1]):
        top.plot(time, top_series[:, i], label=f"pursuer {i + 1}")
        bottom.plot(time, bottom_series[:, i])
    top.set(ylabel=labels[0], title=title)
    bottom.set(ylabel=labels[1], xlabel="t (s)")
    top.legend(fontsize=8)
    if zero_line:
        for ax in (top, bottom):
            ax.axhline(0.0, color="grey", lw=0.5)
    return _save(fig, path)


def errors(record: EpisodeRecord, title: str, path: Path) -> Path:
    """Figs. 4 and 8: distance and line-of-sight errors of each pursuer over time."""
    labels = ("(a) r - r0 (m)", "(b) beta - phi (rad)")
    return _two_panels(record.time, record.err_r, record.err_beta, labels, title, path, True)


def headings(record: EpisodeRecord, title: str, path: Path) -> Path:
    """Fig. 5: the pursuers' headings against the prey's."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for i in range(record.err_r.shape[1]):
        ax.plot(record.time, np.unwrap(record.headings[:, i]), label=f"pursuer {i + 1}")
    ax.plot(record.time, np.unwrap(record.headings[:, -1]), "k--", label="prey")
    ax.set(xlabel="t (s)", ylabel="heading (rad)", title=title)
    ax.legend(fontsize=8)
    return _save(fig, path)


def controls(record: EpisodeRecord, title: str, path: Path) -> Path:
    """Fig. 6: each pursuer's effective acceleration and turn rate."""
    labels = ("(a) a (m/s²)", "(b) omega (rad/s)")
    return _two_panels(record.time, record.accel, record.omega, labels, title, path, False)


def lyapunov(record: EpisodeRecord, gains: LyapunovGains, title: str, path: Path) -> Path:
    """``V_i`` (eq. 20) and the team's ``V`` (eq. 24) on a log scale; shaded where an action
    saturates, dotted where ``V`` rises (the proof's assumptions are broken there)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.5, 4))
    v_i = record.lyapunov_individual(gains)
    v = record.lyapunov_team(gains)
    for i in range(v_i.shape[1]):
        ax.semilogy(record.time, v_i[:, i], lw=1, label=f"V_{i + 1} (eq. 20)")
    ax.semilogy(record.time, v, "k", lw=1.8, label="V (eq. 24)")
    rising = np.concatenate([[False], np.diff(v) > 0])
    ax.semilogy(record.time[rising], v[rising], "r.", ms=2, label="V rising")
    low, high = ax.get_ylim()
    ax.fill_between(
        record.time,
        low,
        high,
        where=record.saturated,
        color="orange",
        alpha=0.25,
        step="mid",
        label="an action saturated",
    )
    ax.set(ylim=(low, high), xlabel="t (s)", ylabel="V", title=title)
    ax.legend(fontsize=7, ncol=2)
    return _save(fig, path)


def write_all(records: dict, gains: LyapunovGains, out: Path) -> list[Path]:
    """Figures 3–8 for the cooperative law (the paper's), ``V(t)`` for case A, and the
    individual law's case A errors for comparison."""
    a, b = records["A", "cooperative"], records["B", "cooperative"]
    return [
        trajectories(a, "Fig. 3 - case A: trajectories", out / "fig3_case_a_trajectories.png"),
        errors(a, "Fig. 4 - case A: relative position errors", out / "fig4_case_a_errors.png"),
        headings(a, "Fig. 5 - case A: headings", out / "fig5_case_a_headings.png"),
        controls(
            a, "Fig. 6 - case A: acceleration and angular rate", out / "fig6_case_a_controls.png"
        ),
        trajectories(b, "Fig. 7 - case B: trajectories", out / "fig7_case_b_trajectories.png"),
        errors(b, "Fig. 8 - case B: relative position errors", out / "fig8_case_b_errors.png"),
        lyapunov(a, gains, "Case A: Lyapunov functions", out / "lyapunov_case_a.png"),
        errors(
            records["A", "individual"],
            "Case A, individual law (eq. 19): errors",
            out / "case_a_individual_errors.png",
        ),
    ]
