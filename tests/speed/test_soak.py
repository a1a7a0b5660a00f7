"""The soak at a small size, on both backends, through its command line."""

import json
import subprocess
import sys

import pytest

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_small_soak_finds_nothing(backend):
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "hunting_env.speed.soak",
            "--agent-steps",
            "30000",
            "--num-envs",
            "16",
            "--backend",
            backend,
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    summary = json.loads(result.stdout)
    assert summary["agent_steps"] >= 30000 and summary["episodes_ended"] > 0
    assert summary["backend"] == backend
    assert summary["memory_at_end_mb"] - summary["memory_after_first_config_mb"] < 5
