"""BenchMARL's suite files tabulated in the main environment
(hunting_env/training/evaluation/benchmarl_runs.py)."""

import dataclasses
import json

import numpy as np
import pytest

from hunting_env import HuntingConfig
from hunting_env.baselines import make_policy
from hunting_env.paper.episodes import play
from hunting_env.training.evaluation.benchmarl_runs import main, summary


def write_run(folder, algo, seed, policy_name, reward_scale=None):
    run = folder / f"{algo}_s{seed}"
    run.mkdir(parents=True)
    arrays = {}
    for scenario in ("straight", "random"):
        cfg = HuntingConfig.from_scenario(scenario, n_pursuers=4)
        scores = play(cfg, make_policy(policy_name, cfg), 6, seed=1_000_000 + seed)
        arrays.update({f"{scenario}/{k}": v for k, v in dataclasses.asdict(scores).items()})
    np.savez(run / "suite.npz", **arrays)
    record = {"algo": algo, "seed": seed, "agent_steps": 4000, "train_seconds": 90.0 + seed}
    record["reward_scale"] = reward_scale
    (run / "run.json").write_text(json.dumps(record))
    return arrays


@pytest.mark.slow
def test_the_summary_gives_the_iqm_over_seeds_of_each_algorithm(tmp_path):
    first = write_run(tmp_path, "mappo", 0, "cooperative")
    second = write_run(tmp_path, "mappo", 1, "cooperative")
    write_run(tmp_path, "masac", 0, "pure_pursuit")
    write_run(tmp_path / "reward_scaled", "mappo", 0, "pure_pursuit", reward_scale=0.01)
    table = summary(tmp_path)
    rows = [
        line for line in table.splitlines() if line.startswith("| straight | benchmarl_mappo |")
    ]
    assert len(rows) == 1
    rate = np.mean([first["straight/success"].mean(), second["straight/success"].mean()])
    assert f"| {rate:.0%} |" in rows[0]
    assert "| random | benchmarl_masac |" in table
    assert "| straight | benchmarl_mappo (reward x 0.01) | 0% |" in table  # its own row
    assert "- benchmarl_mappo: seeds [0, 1], 4,000 agent-steps each, 1.5–1.5 min" in table


def test_a_folder_without_runs_is_refused(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main([str(tmp_path)])
    assert info.value.code == 2 and "holds no BenchMARL run" in capsys.readouterr().err
    (tmp_path / "x_s0").mkdir()
    (tmp_path / "x_s0" / "run.json").write_text("{}")  # a run without its suite is not one
    with pytest.raises(ValueError, match="holds no BenchMARL run"):
        summary(tmp_path)
