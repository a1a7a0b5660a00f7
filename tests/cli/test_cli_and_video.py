"""The hunting-env command line and video export, through their real entry points."""

import subprocess
import sys

import imageio.v2 as imageio
import numpy as np
import pytest

from hunting_env import HuntingConfig
from hunting_env.baselines import CooperativeLyapunovPolicy
from hunting_env.envs.video import episode_frames, write_video

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)

CLI = [sys.executable, "-m", "hunting_env.cli"]


def cli(*args, check=True, cwd=None):
    return subprocess.run([*CLI, *args], capture_output=True, text=True, check=check, cwd=cwd)


def test_help_lists_every_subcommand():
    out = cli("--help").stdout
    for name in ("demo", "reproduce", "train", "evaluate", "benchmark", "speed", "render"):
        assert name in out
    assert "bench " not in out  # the 0.3 name works (below) but is not offered
    for name in ("demo", "render"):
        assert "--out" in cli(name, "--help").stdout
    assert "--algo" in cli("train", "--help").stdout
    assert "--learned" in cli("evaluate", "--help").stdout
    assert "--quick" in cli("speed", "--help").stdout
    assert "--dt" in cli("reproduce", "--help").stdout


def test_demo_writes_video_and_figures(tmp_path):
    result = cli("demo", "--out", str(tmp_path / "demo"), "--size", "160", cwd=tmp_path)
    assert "captured at t = 24.3 s" in result.stdout  # the paper's slots (docs/model.md)
    video = tmp_path / "demo" / "paper_case_a_cooperative.gif"
    frames = imageio.mimread(video)
    # 24.3 s at dt = 0.1 is 243 steps: steps 0, 2, ..., 242, and the last one
    assert len(frames) == 1 + 121 + 1 and frames[0].shape[:2] == (160, 160)
    assert (tmp_path / "demo" / "trajectories.png").stat().st_size > 5000


def test_render_mp4_has_expected_frames_and_size(tmp_path):
    out = tmp_path / "case_b.mp4"
    cli(
        "render",
        "--policy",
        "cooperative",
        "--scenario",
        "paper_case_b",
        "--every",
        "10",
        "--size",
        "128",
        "--out",
        str(out),
    )
    # imageio_ffmpeg directly: imageio's reader leaves ffmpeg's pipes to the garbage collector
    import imageio_ffmpeg

    stream = imageio_ffmpeg.read_frames(str(out))
    size = next(stream)["size"]
    stream.close()
    count, _ = imageio_ffmpeg.count_frames_and_secs(str(out))
    frames = [None] * count
    assert size == (128, 128)
    captured_step = 270  # case B is captured at 27.0 s with dt = 0.1 (the paper's slots)
    assert len(frames) == 1 + -(-captured_step // 10)  # steps 0, 10, ..., and the last one


def test_reproduce_and_speed_run_through_the_cli(tmp_path):
    cli("reproduce", "--out", str(tmp_path / "paper"), "--dt", "0.1", "--duration", "2")
    assert (tmp_path / "paper" / "metrics.md").is_file()
    cli("speed", "--quick", "--out", str(tmp_path / "speed"))
    assert (tmp_path / "speed" / "bench.json").is_file()


def test_the_old_name_of_speed_is_an_alias_that_says_so(tmp_path):
    result = cli("bench", "--quick", "--out", str(tmp_path / "bench"))
    assert "hunting-env bench is now hunting-env speed" in result.stderr
    assert (tmp_path / "bench" / "bench.json").is_file()
    refused = cli("bench", "--bogus", check=False)
    assert refused.returncode == 2
    assert "hunting-env speed: error: unrecognized arguments" in refused.stderr


def test_train_then_evaluate_through_the_cli(tmp_path):
    cli(
        "train",
        "--scenario",
        "straight",
        "--timesteps",
        "2000",
        "--eval-episodes",
        "1",
        "--out",
        str(tmp_path / "train"),
        "--no-progress-bar",
    )
    run = tmp_path / "train" / "straight" / "ppo_s0"
    assert (run / "model.zip").is_file()
    result = cli(
        "evaluate",
        "--policy",
        "random",
        "--learned",
        f"ppo={run}",
        "--scenario",
        "straight",
        "--episodes",
        "2",
        "--out",
        str(tmp_path / "eval"),
    )
    assert "| straight | ppo |" in result.stdout and (tmp_path / "eval" / "results.md").is_file()
    video = tmp_path / "ppo.gif"
    cli(
        "render",
        "--checkpoint",
        str(run),
        "--scenario",
        "straight",
        "--every",
        "50",
        "--size",
        "64",
        "--out",
        str(video),
    )
    assert len(imageio.mimread(video)) == 1 + 500 // 50  # the last step is a multiple of 50


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["render", "--scenario", "nowhere"], "unknown scenario 'nowhere'"),
        (["render", "--checkpoint", "/no/such/run"], "not a training run"),
        (["render", "--policy", "teleport"], "unknown policy 'teleport'"),
        (["render", "--out", "video.avi"], "must end in one of"),
        (["render", "--every", "0"], "--every must be >= 1"),
        (["demo", "--size", "5"], "size=5"),
        (["train", "--seed", "-1"], "--seed -1"),
    ],
)
def test_user_mistakes_are_one_line(args, message, tmp_path):
    result = cli(*args, check=False, cwd=tmp_path)
    assert result.returncode == 2
    assert message in result.stderr and "Traceback" not in result.stderr


def test_frames_are_identical_for_identical_seeds():
    cfg = HuntingConfig.from_scenario("reactive_noisy", max_cycles=20)
    policy = CooperativeLyapunovPolicy(cfg)
    a = list(episode_frames(cfg, policy, seed=4, size=96))
    b = list(episode_frames(cfg, policy, seed=4, size=96))
    c = list(episode_frames(cfg, policy, seed=5, size=96))
    assert len(a) == 21 and all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


def test_write_video_leaves_no_partial_file(tmp_path):
    frames = [np.zeros((32, 32, 3), dtype=np.uint8)] * 3
    assert write_video(frames, tmp_path / "x.gif", fps=5) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.gif"]


def test_train_backend_choice_is_checked():
    result = cli("train", "--backend", "jax", check=False)
    allowed = "--backend 'jax'; allowed: sb3, torchrl, rllib"
    assert result.returncode == 2 and allowed in result.stderr


def test_train_help_lists_the_backend_and_both_spellings_work():
    result = cli("train", "--help")
    assert "--backend" in result.stdout and "--seeds" in result.stdout
    result = cli("train", "--backend=jax", check=False)
    allowed = "--backend 'jax'; allowed: sb3, torchrl, rllib"
    assert result.returncode == 2 and allowed in result.stderr


def test_train_with_rllib_missing_is_one_line():
    import importlib.util

    if importlib.util.find_spec("ray") is not None:
        pytest.skip("ray is installed here; tests_rllib/ covers --backend rllib")
    result = cli("train", "--backend=rllib", check=False)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "ray is not installed; install the 'rllib' extra" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["render", "--checkpoint", ""], "--checkpoint is empty"),
        (["demo", "--out", ""], "--out is empty"),
        (["reproduce", "--tol-r", "-1"], "--tol-r -1.0: allowed a finite number > 0"),
        (["reproduce", "--duration", "inf"], "duration <= 3600"),
        (["reproduce", "--duration", "1e9"], "duration <= 3600"),
    ],
)
def test_empty_or_impossible_arguments_are_refused(args, message):
    result = cli(*args, check=False)
    assert result.returncode == 2 and message in result.stderr
    assert "Traceback" not in result.stderr


def test_version():
    import hunting_env

    assert cli("--version").stdout.strip() == f"hunting-env {hunting_env.__version__}"
