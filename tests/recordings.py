"""Recordings of ``tests/data`` made again by this release, at the SIMD level of the machine
that recorded them (a helper of the observation and world tests)."""

import os
import subprocess
import sys
from pathlib import Path


def simd_of_the_recording() -> dict[str, str]:
    """The environment that gives numpy the SIMD level of the machine that recorded
    ``v0_episodes.npz`` (AVX2): every AVX-512 level this machine has, disabled. numpy's AVX-512
    ``exp`` rounds differently in the last bit (the rewards' precision term moves by up to
    3e-15; observations and dynamics agree exactly), so only at the recording's level can the
    comparison be exact."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    above_avx2 = [
        name
        for name in __cpu_dispatch__
        if (name.startswith("AVX512") or name == "X86_V4") and __cpu_features__.get(name)
    ]
    return {"NPY_DISABLE_CPU_FEATURES": " ".join(above_avx2)} if above_avx2 else {}


def make_again_at_the_recordings_simd(script: Path, out: Path) -> None:
    """Run a recording script of ``tests/data`` into ``out`` at the recording's SIMD level."""
    subprocess.run(
        [sys.executable, str(script), str(out)],
        env={**os.environ, **simd_of_the_recording()},
        check=True,
        capture_output=True,
    )
