"""The paper's figures 3–8 and a figure of the Lyapunov functions, from episode records."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hunting_env.baselines.lyapunov import LyapunovGains
from hunting_env.envs import palette
from hunting_env.paper.episodes import EpisodeRecord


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


def _colour(i: int) -> tuple[float, float, float]:
    return palette.to_matplotlib(palette.pursuer(i))


PREY_COLOUR = palette.to_matplotlib(palette.PREY)


def trajectories(record: EpisodeRecord, r0: float, title: str, path: Path) -> Path:
    """Figs. 3 and 7 (:func:`trajectory_figure`), saved to ``path``."""
    return _save(trajectory_figure(record, r0, title), path)


def trajectory_figure(record: EpisodeRecord, r0: float, title: str):
    """The paths in the plane (left) and, right, the same run seen from the prey (positions
    minus the prey's, the desired circle of radius ``r0`` drawn), where the encirclement that
    the plane's scale hides is visible. Colours are the videos' (``hunting_env.envs.palette``)."""
    plt = _pyplot()
    fig, (world, relative) = plt.subplots(1, 2, figsize=(10, 5))
    n = record.err_r.shape[1]
    prey = record.positions[:, -1]
    for i in range(n):
        path_i = record.positions[:, i]
        world.plot(*path_i.T, color=_colour(i), label=f"pursuer {i + 1}")
        world.plot(*path_i[0], "o", color=_colour(i))
        relative.plot(*(path_i - prey).T, color=_colour(i), lw=1)
        relative.plot(*(path_i[0] - prey[0]), "o", color=_colour(i))
        relative.plot(*(path_i[-1] - prey[-1]), "s", color=_colour(i))
    world.plot(*prey.T, "--", color=PREY_COLOUR, label="prey")
    world.plot(*prey[0], "^", color=PREY_COLOUR)
    world.set(xlabel="x (m)", ylabel="y (m)", title=title, aspect="equal")
    world.legend(fontsize=8)
    angle = np.linspace(0.0, 2.0 * np.pi, 200)
    relative.plot(r0 * np.cos(angle), r0 * np.sin(angle), color="grey", lw=0.8, label="r = r0")
    relative.plot(0.0, 0.0, "^", color=PREY_COLOUR, label="prey")
    limit = 3.0 * r0
    relative.set(
        xlim=(-limit, limit),
        ylim=(-limit, limit),
        aspect="equal",
        xlabel="x - x_p (m)",
        ylabel="y - y_p (m)",
        title="seen from the prey (o start, square end)",
    )
    relative.legend(fontsize=8, loc="upper right")
    return fig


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
        top.plot(time, top_series[:, i], color=_colour(i), label=f"pursuer {i + 1}")
        bottom.plot(time, bottom_series[:, i], color=_colour(i))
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
        heading = np.unwrap(record.headings[:, i])
        ax.plot(record.time, heading, color=_colour(i), label=f"pursuer {i + 1}")
    prey_heading = np.unwrap(record.headings[:, -1])
    ax.plot(record.time, prey_heading, "--", color=PREY_COLOUR, label="prey")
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
        ax.semilogy(record.time, v_i[:, i], lw=1, color=_colour(i), label=f"V_{i + 1} (eq. 20)")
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


def write_all(records: dict, gains: LyapunovGains, r0: float, out: Path) -> list[Path]:
    """Figures 3–8 for the cooperative law (the paper's) in the paper's variant, ``V(t)`` for
    case A, the individual law's case A errors, and, for comparison, the trajectories with the
    nearest slot assignment and the errors without limits. ``records`` maps
    ``(case, law, variant)`` to an episode record."""
    a, b = records["A", "cooperative", "paper"], records["B", "cooperative", "paper"]
    files = [
        trajectories(a, r0, "Fig. 3 - case A: trajectories", out / "fig3_case_a_trajectories.png"),
        errors(a, "Fig. 4 - case A: relative position errors", out / "fig4_case_a_errors.png"),
        headings(a, "Fig. 5 - case A: headings", out / "fig5_case_a_headings.png"),
        controls(
            a, "Fig. 6 - case A: acceleration and angular rate", out / "fig6_case_a_controls.png"
        ),
        trajectories(b, r0, "Fig. 7 - case B: trajectories", out / "fig7_case_b_trajectories.png"),
        errors(b, "Fig. 8 - case B: relative position errors", out / "fig8_case_b_errors.png"),
        lyapunov(a, gains, "Case A: Lyapunov functions", out / "lyapunov_case_a.png"),
        errors(
            records["A", "individual", "paper"],
            "Case A, individual law (eq. 19): errors",
            out / "case_a_individual_errors.png",
        ),
    ]
    for case, name in (("A", "case_a"), ("B", "case_b")):
        files.append(
            trajectories(
                records[case, "cooperative", "nearest"],
                r0,
                f"Case {case}, nearest slot assignment: trajectories",
                out / f"{name}_nearest_trajectories.png",
            )
        )
        files.append(
            errors(
                records[case, "cooperative", "unbounded"],
                f"Case {case} without limits: relative position errors",
                out / f"{name}_unbounded_errors.png",
            )
        )
    return files
