"""Reproduce the paper's simulation study (section IV): figures 3–8, V(t) and a metrics table.

    python -m hunting_env.paper.reproduce                 # writes runs/paper/
    python -m hunting_env.paper.reproduce --out docs/paper --dt 0.01

Runs case A (straight prey) and case B (reactive prey, eq. 26) from the paper's initial state
with the individual (eq. 19) and cooperative (eq. 23) laws, through the environment's batched
core, in three variants (:data:`VARIANTS`): the paper's slot order with the environment's
limits, the nearest slot assignment, and the paper's model without limits. Capture is the
environment's own test with the thresholds stated in the table (the paper gives none).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from hunting_env import HuntingConfig
from hunting_env.baselines.lyapunov import (
    CooperativeLyapunovPolicy,
    IndividualLyapunovPolicy,
    LyapunovGains,
)
from hunting_env.config.command_line import CommandParser, add_dataclass_options
from hunting_env.paper.episodes import (
    EpisodeRecord,
    heading_error,
    record_episode,
    settling_time,
)

PAPER_REPORTS = {
    "A": {"capture": "within 30 s", "headings": "within about 12 s"},
    "B": {"capture": "within 30 s, 'relatively small error'", "headings": "not reported"},
}


VARIANTS = {
    "paper": {},
    "nearest": {"slot_assignment": "nearest"},
    "unbounded": {"unbounded": True},
}
"""``paper``: pursuer ``i`` in slot ``i`` (eq. 1 by index) with the environment's limits;
``nearest``: the slot assignment of least angular travel; ``unbounded``: the paper's slots
without the limits the paper does not have (``hunting_env.config.PAPER_UNBOUNDED``)."""

MAX_DURATION = 3600.0
"""Longest run the reproduction simulates (s): a longer one only spends memory on the same plot."""


@dataclass
class Args:
    """The reproduction's options; each field is the command-line option of its name."""

    out: str = "runs/paper"
    """Folder for the figures and tables."""
    dt: float = 0.01
    """Integration and control step (s); the paper does not state its step."""
    duration: float = 60.0
    """Simulated seconds per run."""
    tol_r: float = 1.0
    """Capture threshold on every |r_i - r0| (m)."""
    tol_beta: float = 0.1
    """Capture threshold on every |wrap(beta_i - phi_i)| (rad)."""
    hold: float = 1.0
    """Seconds the thresholds must hold for a capture."""
    heading_tol: float = 0.1
    """Headings count as converged once every |theta_i - theta_p| stays below this (rad)."""


def case_config(case: str, args: Args, variant: str = "paper") -> HuntingConfig:
    """Case ``A`` or ``B`` in ``variant``, with the step, duration and capture thresholds of
    ``args``; capture is detected and reported but does not end the run, so the figures show
    the whole duration."""
    make = HuntingConfig.paper_case_a if case == "A" else HuntingConfig.paper_case_b
    return make(
        **VARIANTS[variant],
        dt=args.dt,
        max_cycles=round(args.duration / args.dt),
        capture_tol_r=args.tol_r,
        capture_tol_beta=args.tol_beta,
        capture_hold_time=args.hold,
        terminate_on_capture=False,
    )


def run_case(case: str, law: str, args: Args, variant: str = "paper") -> EpisodeRecord:
    """Record case ``A`` or ``B`` with the ``individual`` or ``cooperative`` law."""
    cfg = case_config(case, args, variant)
    policy = (CooperativeLyapunovPolicy if law == "cooperative" else IndividualLyapunovPolicy)(cfg)
    return record_episode(cfg, policy)


def metrics(record: EpisodeRecord, args: Args) -> dict:
    """Capture, settling and heading-convergence times, final and peak errors and controls."""
    headings = (np.abs(heading_error(record)) <= args.heading_tol).all(1)
    tail = record.time >= record.time[-1] - 5.0
    return {
        "capture_time_s": record.captured_at,
        "errors_settled_s": settling_time(record.time, record.in_tolerance),
        "headings_converged_s": settling_time(record.time, headings),
        "final_max_abs_err_r_m": float(np.abs(record.err_r[tail]).max()),
        "final_max_abs_err_beta_rad": float(np.abs(record.err_beta[tail]).max()),
        "peak_abs_err_r_m": float(np.abs(record.err_r).max()),
        "peak_abs_accel": float(np.abs(record.accel).max()),
        "peak_abs_omega": float(np.abs(record.omega).max()),
        "saturated_s": float(record.saturated.sum() * (record.time[1] - record.time[0])),
    }


def _fmt(value) -> str:
    return "never" if value is None else f"{value:.2f}"


def markdown_table(rows: list[dict], args: Args) -> str:
    """The metrics of every run beside the paper's reports, as Markdown."""
    lines = [
        f"Capture: every |r_i - r0| <= {args.tol_r} m and |beta_i - phi_i| <= {args.tol_beta} rad, "
        f"held {args.hold} s. Headings converged: every |theta_i - theta_p| <= {args.heading_tol} "
        f"rad to the end. Final errors: the largest over the last 5 s. dt = {args.dt} s. "
        "Variants: `paper`, pursuer i in slot i (the paper's order) with the environment's "
        "limits; `nearest`, the slot assignment of least angular travel; `unbounded`, the "
        "paper's slots without the acceleration, turn-rate, speed and prey turn limits.",
        "",
        "| case | law | variant | capture (s) | errors settled (s) | headings converged (s) "
        "| final max abs e_r (m) "
        "| final max abs e_beta (rad) | peak abs a (m/s²) | peak abs omega (rad/s) | paper |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        m = row["metrics"]
        paper = PAPER_REPORTS[row["case"]]
        lines.append(
            f"| {row['case']} | {row['law']} | {row['variant']} | {_fmt(m['capture_time_s'])} | "
            f"{_fmt(m['errors_settled_s'])} | {_fmt(m['headings_converged_s'])} | "
            f"{m['final_max_abs_err_r_m']:.3f} | {m['final_max_abs_err_beta_rad']:.3f} | "
            f"{m['peak_abs_accel']:.2f} | {m['peak_abs_omega']:.2f} | "
            f"capture {paper['capture']}; headings {paper['headings']} |"
        )
    return "\n".join(lines) + "\n"


def run(args: Args) -> dict:
    """Run both cases with both laws; write the figures and the tables."""
    from hunting_env.paper import figures as paper_figures

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    records, rows = {}, []
    for variant in VARIANTS:
        for case in ("A", "B"):
            for law in ("individual", "cooperative"):
                record = run_case(case, law, args, variant)
                records[case, law, variant] = record
                row = {"case": case, "law": law, "variant": variant}
                rows.append({**row, "metrics": metrics(record, args)})
    files = paper_figures.write_all(records, LyapunovGains(), case_config("A", args).r0, out)
    table = markdown_table(rows, args)
    (out / "metrics.md").write_text(table)
    (out / "metrics.json").write_text(json.dumps({"args": asdict(args), "rows": rows}, indent=2))
    files += [out / "metrics.md", out / "metrics.json"]
    print(table)
    print("wrote:", *(str(f) for f in files), sep="\n  ")
    return {"rows": rows, "files": [str(f) for f in files]}


def parse_args(argv: list[str] | None = None) -> Args:
    """``Args`` from the command line, with the step and duration checked."""
    parser = CommandParser("hunting-env reproduce", description=__doc__.split("\n")[0])
    add_dataclass_options(parser, Args)
    parsed = parser.parse_args(argv)
    args = Args(**vars(parsed))
    if not (0 < args.dt <= 0.5 and 2 * args.dt < args.duration <= MAX_DURATION):
        parser.error(
            f"--dt {args.dt} / --duration {args.duration}: need 0 < dt <= 0.5 and "
            f"2 dt < duration <= {MAX_DURATION:g} s"
        )
    for name in ("tol_r", "tol_beta", "heading_tol"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value > 0):
            parser.error(f"--{name.replace('_', '-')} {value}: allowed a finite number > 0")
    if not (math.isfinite(args.hold) and args.hold >= 0):
        parser.error(f"--hold {args.hold}: allowed a finite number >= 0")
    if args.tol_beta > math.pi:
        parser.error(f"--tol-beta {args.tol_beta}: allowed at most pi")
    return args


def main(argv: list[str] | None = None) -> dict:
    """Command line: parse ``argv`` and run."""
    return run(parse_args(argv))


if __name__ == "__main__":
    main()
