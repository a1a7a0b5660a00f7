"""The examples of docs/train_with_your_library.md run as printed, at a tiny budget, and report
what their page says they report: the suite's capture rates, the agent-steps, the curve."""

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
SUITE = {"straight", "reactive", "reactive_noisy", "random", "paper_case_a", "paper_case_b"}

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)

TINY = {
    "torchrl_mappo.py": (
        ["--agent-steps", "3000", "--frames-per-batch", "1000", "--minibatch-size", "500"]
        + ["--epochs", "1"],
        3000,
    ),
    "sb3_vec_env.py": (
        ["--agent-steps", "2000", "--episodes", "4", "--n-steps", "32", "--batch-size", "128"],
        2000,
    ),
    "sb3_supersuit.py": (
        ["--agent-steps", "1000", "--copies", "2", "--n-steps", "32", "--batch-size", "64"],
        1000,
    ),
}


@pytest.mark.parametrize("script", sorted(TINY))
def test_an_example_trains_and_reports_the_suite(tmp_path, script):
    options, budget = TINY[script]
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / script), *options, "--eval-episodes", "2"]
        + ["--out", str(tmp_path)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    report = json.loads((tmp_path / "result.json").read_text())
    assert set(report["capture"]) == SUITE
    assert all(0.0 <= rate <= 1.0 for rate in report["capture"].values())
    assert report["agent_steps"] >= budget and report["seconds"] > 0
    steps = [point["agent_steps"] for point in report["curve"]]
    assert steps and steps == sorted(steps) and steps[-1] <= report["agent_steps"]
    if script == "torchrl_mappo.py":  # the actor, as a run the package plays (checked there)
        from hunting_env.benchmark.play import task_scores
        from hunting_env.training.backends.benchmarl.policy import BenchMARLPolicy
        from hunting_env.training.runs.policy import load_run

        policy = load_run(tmp_path)
        assert isinstance(policy, BenchMARLPolicy) and policy.obs_version == 1
        assert task_scores("straight", lambda cfg: policy, episodes=2)["episodes"] == 2
    if script.startswith("sb3"):  # the model, as a run the package plays
        from stable_baselines3 import PPO

        from hunting_env.benchmark.play import task_scores
        from hunting_env.training.runs.policy import load_run

        policy, model = load_run(tmp_path), PPO.load(tmp_path / "model.zip", device="cpu")
        obs = np.random.default_rng(0).normal(size=(5, policy.obs_size)).astype(np.float32)
        assert np.allclose(policy(obs), model.predict(obs, deterministic=True)[0])
        assert task_scores("straight", lambda cfg: policy, episodes=2)["episodes"] == 2


def test_the_supersuit_path_reports_an_ended_episodes_capture():
    """SuperSuit merges the reset's infos over an ended episode's; the example's wrapper keeps the
    ended episode's ``is_success`` (SB3's success rate, the curve). Tolerances this wide capture
    at the first step."""
    import supersuit

    sys.path.insert(0, str(EXAMPLES))
    try:
        import sb3_supersuit
    finally:
        sys.path.remove(str(EXAMPLES))
    wide = dict(capture_tol_r=1000.0, capture_tol_beta=np.pi, capture_hold_time=0.0)

    def first_step(venv):
        venv.reset()
        _, rewards, dones, infos = venv.step(np.zeros((venv.num_envs, 2), dtype=np.float32))
        assert dones.all() and (rewards > 5.0).all()  # ended by the capture, its reward paid
        return [info["is_success"] for info in infos]

    assert first_step(sb3_supersuit.vector_env("straight", 2, **wide)) == [True] * 6
    plain = supersuit.pettingzoo_env_to_vec_env_v1(
        sb3_supersuit.hunting_v2.parallel_env(scenario="straight", **wide)
    )
    plain = supersuit.concat_vec_envs_v1(plain, 1, num_cpus=0, base_class="stable_baselines3")
    assert first_step(plain) == [False] * 3  # what the wrapper mends


def test_the_value_scale_counts_the_returns_beyond_a_clip():
    def share(clip):
        result = subprocess.run(
            [sys.executable, str(EXAMPLES / "value_scale.py"), "--episodes", "4", "--clip", clip],
            capture_output=True,
            text=True,
            cwd=EXAMPLES,
        )
        assert result.returncode == 0, result.stderr[-3000:]
        return json.loads(result.stdout)

    default, wide = share("10"), share("1e6")
    assert 0.0 < default["beyond_clip"] <= 1.0 and wide["beyond_clip"] == 0.0
    assert 0.0 < default["median"] <= default["p90"] == wide["p90"]


def test_the_page_shows_every_example():
    page = (ROOT / "docs" / "train_with_your_library.md").read_text()
    for script in TINY:
        assert f'--8<-- "examples/{script}"' in page, script


def _rllib_label(args: dict) -> str:
    """The results table's label of an RLlib run: on RLlib's own training batch (4,000
    environment steps in 30 epochs of 128, the example's default), or on the batch of 20,000 in
    10 epochs of 1,000 that the example took before, with the value clip RLlib's or lifted."""
    if (args["batch_size"], args["minibatch_size"], args["epochs"]) == (4000, 128, 30):
        return "RLlib PPO (`examples/rllib_ppo.py`)"
    if args.get("vf_clip_param") == "inf":
        return "RLlib PPO, the same batch, value clip lifted"
    return "RLlib PPO, a batch of 20,000 in 10 epochs of 1,000"


def test_the_curves_of_the_committed_runs_are_drawn(tmp_path):
    runs = sorted((ROOT / "docs" / "eval" / "stock_trainers").glob("*.json"))
    page = (ROOT / "docs" / "train_with_your_library.md").read_text()
    assert len(runs) >= 9  # three trainers, three seeds each, and BenchMARL's
    for run in runs:
        report = json.loads(run.read_text())
        assert set(report["capture"]) == SUITE
        seed, straight = report["args"]["seed"], report["capture"]["straight"]
        if report["library"] == "benchmarl":  # each BenchMARL and RLlib run is in the table
            passes = report["args"]["minibatch_iters"]  # 45: BenchMARL's own, the default
            passes = "BenchMARL's 45 passes" if passes == 45 else f"{passes} passes"
            label = f"BenchMARL {report['algorithm'].upper()}, {passes}"
        elif report["library"] == "rllib":  # the value clip lifted, RLlib's batch, or neither
            label = _rllib_label(report["args"])
        else:  # the page: the nine runs of TorchRL and SB3 capture the whole suite
            assert min(report["capture"].values()) == 1.0, run.name
            continue
        row = rf"\| {re.escape(label)} [^|]*\| {seed} \| {straight:.0%} "
        assert re.search(row, page), run.name
    for metric in ("capture_rate", "episode_return_mean"):
        out = tmp_path / f"{metric}.png"
        command = [sys.executable, str(EXAMPLES / "plot_curves.py"), *map(str, runs)]
        command += ["--metric", metric, "--out", str(out)]
        result = subprocess.run(command, capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        assert out.stat().st_size > 10_000
