"""examples/rllib_ppo.py (docs/train_with_your_library.md) runs as printed at a tiny budget, on
``PPOConfig()``'s defaults, and reports the suite's capture rates and its curve."""

import argparse
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SUITE = {"straight", "reactive", "reactive_noisy", "random", "paper_case_a", "paper_case_b"}


def _not_json(constant: str):
    raise AssertionError(f"result.json holds {constant}, which is not JSON")


def _example():
    sys.path.insert(0, str(EXAMPLES))
    try:
        import rllib_ppo
    finally:
        sys.path.remove(str(EXAMPLES))
    return rllib_ppo


TINY = ["--batch-size", "1000", "--minibatch-size", "500", "--epochs", "1"]
TINY += ["--envs-per-runner", "2", "--eval-episodes", "2", "--checkpoint-every", "1"]
"""A training iteration of 1,000 environment steps (3,000 agent-steps), a checkpoint after each."""


def _run(out: Path, agent_steps: int, *options: str) -> dict:
    """The example as printed, at ``TINY``'s batch, trained to ``agent_steps`` in ``out``."""
    command = [sys.executable, str(EXAMPLES / "rllib_ppo.py"), "--agent-steps", str(agent_steps)]
    command += [*TINY, *options, "--out", str(out)]
    result = subprocess.run(command, capture_output=True, text=True, cwd=out.parent, timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    return json.loads((out / "result.json").read_text(), parse_constant=_not_json)


@pytest.fixture(scope="module")
def trained(tmp_path_factory) -> Path:
    """One training iteration's run folder, with its checkpoint."""
    out = tmp_path_factory.mktemp("rllib") / "run"
    _run(out, 3000)
    return out


def test_the_example_trains_and_reports_the_suite(trained):
    report = json.loads((trained / "result.json").read_text(), parse_constant=_not_json)
    assert report["library"] == "rllib" and set(report["capture"]) == SUITE
    assert all(0.0 <= rate <= 1.0 for rate in report["capture"].values())
    assert report["agent_steps"] >= 3000 and report["seconds"] > 0
    steps = [point["agent_steps"] for point in report["curve"]]
    assert steps == sorted(steps) and steps[-1] == report["agent_steps"]
    assert all(0.0 <= point["capture_rate"] <= 1.0 for point in report["curve"])
    assert all(np.isfinite(point["vf_loss_unclipped"]) for point in report["curve"])
    # the actor, exported (and checked against RLlib's module), plays without Ray
    from hunting_env import HuntingConfig
    from hunting_env.benchmark.play import task_scores
    from hunting_env.observe.observation import obs_dim
    from hunting_env.training.runs.policy import load_run

    policy = load_run(trained)
    assert policy.record["args"]["backend"] == "rllib"
    actions = policy(np.zeros((4, 3, obs_dim(HuntingConfig.from_scenario("mixed", obs_version=1)))))
    assert actions.shape == (4, 3, 2) and np.abs(actions).max() <= 1.0
    assert task_scores("straight", lambda cfg: policy, episodes=2)["episodes"] == 2


def test_the_value_clip_is_rllibs_unless_the_one_option_changes_it():
    rllib_ppo = _example()
    settings = dict(batch_size=1000, minibatch_size=500, epochs=1, envs_per_runner=2, seed=0)
    default = rllib_ppo.build_config(argparse.Namespace(vf_clip_param=None, **settings))
    changed = rllib_ppo.build_config(argparse.Namespace(vf_clip_param=math.inf, **settings))
    assert default.vf_clip_param == 10.0 and changed.vf_clip_param == math.inf
    for name in ("lr", "gamma", "lambda_", "clip_param", "entropy_coeff", "kl_coeff"):
        assert getattr(default, name) == getattr(changed, name), name


def test_the_training_batch_is_rllibs_unless_an_option_changes_it():
    from ray.rllib.algorithms.ppo import PPOConfig

    rllib_ppo, stock = _example(), PPOConfig()
    given = dict(batch_size=None, minibatch_size=None, epochs=None, vf_clip_param=None)
    given.update(envs_per_runner=2, seed=0)
    default = rllib_ppo.build_config(argparse.Namespace(**given))
    for setting in rllib_ppo.CHANGEABLE.values():
        assert getattr(default, setting) == getattr(stock, setting), setting
    assert default.train_batch_size_per_learner == 4000 and default.minibatch_size == 128
    changed = rllib_ppo.build_config(argparse.Namespace(**{**given, "batch_size": 1000}))
    assert changed.train_batch_size_per_learner == 1000
    assert (changed.minibatch_size, changed.num_epochs) == (stock.minibatch_size, stock.num_epochs)


def test_an_unclipped_value_loss_and_missing_statistics_are_written_as_json():
    rllib_ppo = _example()
    options = dict(out=Path("runs"), seed=0)
    for clip, written in ((None, None), (10.0, 10.0), (math.inf, "inf")):
        text = json.dumps(rllib_ppo.settings(argparse.Namespace(vf_clip_param=clip, **options)))
        assert json.loads(text, parse_constant=_not_json)["vf_clip_param"] == written
    assert rllib_ppo._number(float("nan")) is None and rllib_ppo._number(np.float32(2.5)) == 2.5
    assert rllib_ppo._number(None) is None


def test_a_resumed_run_goes_on_from_its_checkpoint(trained, tmp_path):
    finished = tmp_path / "finished"
    shutil.copytree(trained, finished)
    again = _run(finished, 3000, "--resume")  # nothing left to train: the checkpoint's module
    assert (finished / "model.pt").read_bytes() == (trained / "model.pt").read_bytes()
    assert again["curve"] == json.loads((trained / "result.json").read_text())["curve"]
    longer = tmp_path / "longer"
    shutil.copytree(trained, longer)
    report = _run(longer, 6000, "--resume")  # RLlib's lifetime count goes on from 3,000
    assert [point["agent_steps"] for point in report["curve"]] == [3000, 6000]
    assert report["agent_steps"] == 6000 and report["seconds"] > again["seconds"]
    assert json.loads((longer / "run.json").read_text())["agent_steps"] == 6000
    assert (longer / "model.pt").read_bytes() != (trained / "model.pt").read_bytes()


def _resume_args(out: Path, **changed) -> argparse.Namespace:
    given = dict(batch_size=1000, minibatch_size=500, epochs=1, vf_clip_param=10.0, seed=0)
    given.update(envs_per_runner=2, agent_steps=6000, eval_episodes=2, checkpoint_every=1)
    return argparse.Namespace(**{**given, **changed, "out": out, "resume": True})


def test_resume_refuses_a_run_trained_otherwise_and_a_folder_without_a_checkpoint(
    trained, tmp_path
):
    rllib_ppo = _example()
    curve, seconds = rllib_ppo.progress(_resume_args(trained))
    assert [point["agent_steps"] for point in curve] == [3000] and seconds > 0
    for changed in ({"seed": 1}, {"batch_size": 4000}, {"vf_clip_param": math.inf}):
        with pytest.raises(SystemExit, match=next(iter(changed))):
            rllib_ppo.progress(_resume_args(trained, **changed))
    with pytest.raises(SystemExit, match="no checkpoint"):
        rllib_ppo.progress(_resume_args(tmp_path))
    for option in ("--agent-steps", "--checkpoint-every"):
        with pytest.raises(SystemExit):
            rllib_ppo.main([option, "0", "--out", str(tmp_path)])
