"""RLlib on a local Ray instance: one training iteration, one evaluation, and the Lyapunov law
as a non-trainable RLlib module. Runs in the RLlib virtual environment (gymnasium 1.2.2)."""

import json
import subprocess
import sys

import gymnasium
import numpy as np


def run(*args, timeout=600):
    return subprocess.run(
        [sys.executable, "-m", *args], capture_output=True, text=True, timeout=timeout
    )


def tiny(batch, cycles, episodes, out):
    """Options of one short RLlib iteration writing to ``out``."""
    return (
        "--iterations",
        "1",
        "--batch-size",
        str(batch),
        "--epochs",
        "1",
        "--max-cycles",
        str(cycles),
        "--eval-episodes",
        str(episodes),
        "--out",
        str(out),
    )


def test_gymnasium_is_the_version_rllib_pins():
    assert gymnasium.__version__ == "1.2.2"


def test_one_iteration_one_evaluation_and_the_scripted_module(tmp_path):
    result = run("hunting_env.training.rllib_train", *tiny(600, 60, 2, tmp_path), "--compare")
    assert result.returncode == 0, result.stderr[-3000:]
    summary = json.loads((tmp_path / "rllib_summary.json").read_text())
    assert summary["history"][0]["env_steps"] >= 600
    assert summary["history"][0]["modules_trained"] == ["shared"]
    learned, scripted = summary["learned_eval_return"], summary["lyapunov_eval_return"]
    assert np.isfinite(learned) and np.isfinite(scripted)
    # an untrained policy barely moves; the Lyapunov law closes in on its slot
    assert scripted > learned


def test_one_iteration_trains_the_pursuers_and_the_prey_module(tmp_path):
    result = run("hunting_env.training.rllib_train", *tiny(600, 60, 1, tmp_path), "--prey-agent")
    assert result.returncode == 0, result.stderr[-3000:]
    summary = json.loads((tmp_path / "rllib_summary.json").read_text())
    assert summary["history"][0]["modules_trained"] == ["prey", "shared"]
    assert np.isfinite(summary["learned_eval_return"])


def test_user_mistake_is_one_line():
    result = run("hunting_env.training.rllib_train", "--scenario", "nowhere")
    assert result.returncode == 2 and "unknown scenario" in result.stderr
    assert "Traceback" not in result.stderr


def test_cli_routes_train_to_rllib(tmp_path):
    result = run("hunting_env.cli", "train", "--backend", "rllib", *tiny(300, 30, 1, tmp_path))
    assert result.returncode == 0, result.stderr[-3000:]
    summary = json.loads((tmp_path / "rllib_summary.json").read_text())
    assert summary["history"][0]["env_steps"] >= 300


def test_older_pettingzoo_without_a_registry_still_imports():
    import pettingzoo

    import hunting_env

    assert pettingzoo.__version__ == "1.24.3"
    assert not hasattr(pettingzoo, "register")
    assert hunting_env.register_pettingzoo() is False
    env = hunting_env.parallel_env()
    env.reset(seed=0)
    assert len(env.agents) == 3
