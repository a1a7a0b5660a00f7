"""RLlib on a local Ray instance: one training iteration, one evaluation, and the Lyapunov law
as a non-trainable RLlib module. Runs in the RLlib virtual environment (gymnasium 1.2.2)."""

import json
import subprocess
import sys

import gymnasium
import numpy as np


def test_gymnasium_is_the_version_rllib_pins():
    assert gymnasium.__version__ == "1.2.2"


def test_one_iteration_one_evaluation_and_the_scripted_module(tmp_path):
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "training.rllib_train",
            "--iterations",
            "1",
            "--batch-size",
            "600",
            "--epochs",
            "1",
            "--max-cycles",
            "60",
            "--eval-episodes",
            "2",
            "--compare",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    summary = json.loads((tmp_path / "rllib_summary.json").read_text())
    assert summary["history"][0]["env_steps"] >= 600
    learned, scripted = summary["learned_eval_return"], summary["lyapunov_eval_return"]
    assert np.isfinite(learned) and np.isfinite(scripted)
    # an untrained policy barely moves; the Lyapunov law closes in on its slot
    assert scripted > learned


def test_user_mistake_is_one_line():
    result = subprocess.run(
        [sys.executable, "-m", "training.rllib_train", "--scenario", "nowhere"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2 and "unknown scenario" in result.stderr
    assert "Traceback" not in result.stderr


def test_cli_routes_train_to_rllib(tmp_path):
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "hunting_env.cli",
            "train",
            "--backend",
            "rllib",
            "--iterations",
            "1",
            "--batch-size",
            "300",
            "--epochs",
            "1",
            "--max-cycles",
            "30",
            "--eval-episodes",
            "1",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    assert (
        json.loads((tmp_path / "rllib_summary.json").read_text())["history"][0]["env_steps"] >= 300
    )


def test_older_pettingzoo_without_a_registry_still_imports():
    import pettingzoo

    import hunting_env

    assert pettingzoo.__version__ == "1.24.3"
    assert not hasattr(pettingzoo, "register")
    assert hunting_env.register_pettingzoo() is False
    env = hunting_env.parallel_env()
    env.reset(seed=0)
    assert len(env.agents) == 3
