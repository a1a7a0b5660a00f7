"""examples/benchmarl_ppo.py (docs/train_with_your_library.md) runs as printed at a tiny budget,
on BenchMARL's shipped configuration, and reports the suite's capture rates and its curve."""

import io
import json
import subprocess
import sys
from pathlib import Path

import pytest
import torch

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SUITE = {"straight", "reactive", "reactive_noisy", "random", "paper_case_a", "paper_case_b"}
TINY = ["--agent-steps", "6000", "--frames-per-batch", "1000", "--envs-per-batch", "2"]


@pytest.mark.parametrize("algo", ["mappo", "ippo"])
def test_the_example_trains_and_reports_the_suite(tmp_path, algo):
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / "benchmarl_ppo.py"), "--algo", algo, *TINY]
        + ["--minibatch-iters", "1", "--eval-episodes", "2", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    report = json.loads((tmp_path / "result.json").read_text())
    assert report["library"] == "benchmarl" and report["algorithm"] == algo
    assert set(report["capture"]) == SUITE
    assert all(0.0 <= rate <= 1.0 for rate in report["capture"].values())
    assert report["agent_steps"] >= 6000 and report["seconds"] > 0
    steps = [point["agent_steps"] for point in report["curve"]]
    assert steps == sorted(steps) and steps[-1] == report["agent_steps"]
    # the actor plays without BenchMARL, and --restore exports the same actor again
    from hunting_env.benchmark.play import task_scores
    from hunting_env.training.runs.policy import load_run

    policy = load_run(tmp_path)
    assert task_scores("straight", lambda cfg: policy, episodes=2)["episodes"] == 2
    first = (tmp_path / "model.pt").read_bytes()
    (checkpoint,) = tmp_path.glob("*/checkpoints/checkpoint_*.pt")
    again = subprocess.run(
        [sys.executable, str(EXAMPLES / "benchmarl_ppo.py"), "--algo", algo, *TINY]
        + ["--eval-episodes", "2", "--out", str(tmp_path), "--restore", str(checkpoint)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert again.returncode == 0, again.stderr[-3000:]
    restored = json.loads((tmp_path / "result.json").read_text())
    assert restored["capture"] == report["capture"] and restored["curve"] == report["curve"]
    exported = torch.load(tmp_path / "model.pt")["actor"]
    original = torch.load(io.BytesIO(first))["actor"]
    assert all(torch.equal(exported[k], original[k]) for k in original)
    # --resume trains the finished run on from its last checkpoint, Adam's state included
    resumed = subprocess.run(
        [sys.executable, str(EXAMPLES / "benchmarl_ppo.py"), "--algo", algo, *TINY[2:]]
        + ["--agent-steps", "12000", "--minibatch-iters", "1", "--eval-episodes", "2"]
        + ["--out", str(tmp_path), "--resume"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    longer = json.loads((tmp_path / "result.json").read_text())
    assert longer["curve"][: len(report["curve"])] == report["curve"]
    assert [point["agent_steps"] for point in longer["curve"]][-1] == longer["agent_steps"] == 12000
    assert longer["seconds"] > report["seconds"] and longer["args"]["resume"]
    trained_on = torch.load(tmp_path / "model.pt")["actor"]
    assert not all(torch.equal(trained_on[k], original[k]) for k in original)
    last = max(tmp_path.glob("*/checkpoints/checkpoint_*.pt"), key=lambda p: int(p.stem[11:]))
    assert int(last.stem[11:]) == 12000 // 3
    optimizers = torch.load(last, weights_only=False)["optimizers"]
    assert optimizers and all(
        state["state"] for group in optimizers.values() for state in group.values()
    )


@pytest.mark.parametrize(
    ("record", "change", "refusal"),
    [
        (None, [], "holds no finished run"),
        ("whole", ["--seed", "1"], "trained with other seed"),
        ("whole", ["--agent-steps", "3000"], "--agent-steps must be more"),
        ("lacks minibatch_iters", [], "trained with other minibatch_iters"),  # older code's
    ],
)
def test_resume_refuses_a_run_it_cannot_go_on_with(tmp_path, record, change, refusal):
    if record:  # a finished run's record: what --resume reads before any work
        (tmp_path / "run" / "exp" / "checkpoints").mkdir(parents=True)
        (tmp_path / "run" / "exp" / "checkpoints" / "checkpoint_1000.pt").write_bytes(b"")
        finished = {"algo": "mappo", "seed": 0, "frames_per_batch": 1000, "envs_per_batch": 2}
        settings = {**finished, "minibatch_iters": 1}
        settings = {k: v for k, v in settings.items() if not record.endswith(" " + k)}
        saved = {"args": settings, "agent_steps": 3000}
        (tmp_path / "run" / "result.json").write_text(json.dumps(saved))
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / "benchmarl_ppo.py"), *TINY[2:], "--minibatch-iters", "1"]
        + ["--out", str(tmp_path / "run"), "--resume", *change],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert result.returncode != 0 and refusal in result.stderr, result.stderr[-2000:]


def test_the_task_config_is_benchmarls_layout_and_is_checked(tmp_path):
    sys.path.insert(0, str(EXAMPLES))
    try:
        from benchmarl_ppo import TASK_CONFIG, task_config
    finally:
        sys.path.remove(str(EXAMPLES))
    assert TASK_CONFIG.parts[-4:] == ("conf", "task", "hunting", "mixed.yaml")
    assert task_config() == {
        "n_pursuers": 3,
        "obs_version": 1,
        "reward_version": 2,
        "terminate_on_capture": True,
    }
    bad = tmp_path / "mixed.yaml"
    bad.write_text("n_pursuers: 3\nreward_verison: 2\n")
    with pytest.raises(ValueError, match="reward_verison"):
        task_config(bad)


def test_the_passes_are_benchmarls_unless_the_option_changes_them(tmp_path):
    from benchmarl.experiment import ExperimentConfig

    sys.path.insert(0, str(EXAMPLES))
    try:
        from benchmarl_ppo import passes
    finally:
        sys.path.remove(str(EXAMPLES))
    stock = ExperimentConfig.get_from_yaml().on_policy_n_minibatch_iters
    assert passes(None) == stock == 45 and passes(10) == 10
    for option in ("--minibatch-iters", "--agent-steps"):  # refused before any work
        result = subprocess.run(
            [sys.executable, str(EXAMPLES / "benchmarl_ppo.py"), option, "0"]
            + ["--out", str(tmp_path / "refused")],
            capture_output=True,
            text=True,
            cwd=tmp_path,
        )
        assert result.returncode == 2 and "must be >= 1" in result.stderr, option
        assert not (tmp_path / "refused").exists()
