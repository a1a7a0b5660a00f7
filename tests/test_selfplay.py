"""Self-play through the command line, with resume, and the pools of opponents it plays."""

import json
import subprocess
import sys

import numpy as np
import pytest

from hunting_env import HuntingConfig
from hunting_env.baselines.prey_policies import prey_policy
from hunting_env.baselines.registry import Pool, team_policy
from hunting_env.training.policy import LearnedPolicy

ROUND = ("--side", "both", "--scenario", "reactive", "--round-timesteps", "4000",
         "--eval-episodes", "2", "--no-progress-bar")  # fmt: skip


def train(*args):
    return subprocess.run(
        [sys.executable, "-m", "hunting_env.cli", "train", *args],
        capture_output=True,
        text=True,
        check=True,
    )


def test_self_play_runs_its_rounds_and_resumes_after_the_last(tmp_path):
    out = str(tmp_path / "sp")
    train(*ROUND, "--rounds", "2", "--out", out)
    folder = tmp_path / "sp" / "reactive" / "ppo_selfplay_s0"
    first = json.loads((folder / "selfplay.json").read_text())["rounds"]
    assert [r["round"] for r in first] == [1, 2]
    resumed = train(*ROUND, "--rounds", "3", "--out", out, "--resume")
    assert "self-play round 3 of 3 done" in resumed.stdout
    assert "round 1 of" not in resumed.stdout and "round 2 of" not in resumed.stdout
    rounds = json.loads((folder / "selfplay.json").read_text())["rounds"]
    assert rounds[:2] == first and rounds[2]["round"] == 3
    # each side goes on from its last round, and meets the other's past rounds
    assert [r["pursuers_steps"] for r in rounds] == sorted({r["pursuers_steps"] for r in rounds})
    assert [r["prey_steps"] for r in rounds] == sorted({r["prey_steps"] for r in rounds})
    assert rounds[2]["pursuers_opponents"][1:] == [
        str(tmp_path / "sp" / "reactive" / "ppo_selfplay_s0" / "rounds" / str(j) / "prey")
        for j in (1, 2)
    ]
    assert len(rounds[2]["prey_opponents"]) == 4  # the law and the team's rounds 1..3
    for k in (1, 2, 3):
        team = LearnedPolicy(folder / "rounds" / str(k) / "pursuers")
        prey = LearnedPolicy(folder / "rounds" / str(k) / "prey")
        assert (team.side, prey.side) == ("pursuers", "prey")
    leftovers = [p for p in (folder / "rounds").iterdir() if p.name.startswith(".")]
    assert leftovers == []  # every snapshot was written whole


def test_a_pool_gives_each_episode_one_member():
    members = [
        lambda obs, k=k: np.full((len(obs), 1), float(k), dtype=np.float32) for k in range(3)
    ]
    actions = Pool(members)(np.zeros((7, 23)))
    assert actions[:, 0].tolist() == [0, 1, 2, 0, 1, 2, 0]
    with pytest.raises(ValueError, match="at least one"):
        Pool([])


def test_pools_by_name_mix_scripted_members():
    cfg = HuntingConfig(prey_mode="agent")
    pool = prey_policy("straight,reactive", cfg)
    assert isinstance(pool, Pool) and len(pool.members) == 2
    team = team_policy("cooperative,individual", cfg)
    assert isinstance(team, Pool) and team(np.zeros((4, 3, 12))).shape == (4, 3, 2)


def test_the_self_play_recipe_keeps_the_recipes_slots_at_one_team_size(tmp_path):
    import yaml

    from hunting_env.training.hyperparams import HYPERPARAMS_DIR, mixture_configs
    from hunting_env.training.selfplay import pursuers_recipe

    recipe = yaml.safe_load((HYPERPARAMS_DIR / "ppo.yml").read_text())["default"]
    derived = yaml.safe_load(pursuers_recipe("ppo", 3, 9_000_000, tmp_path).read_text())["default"]
    base = HuntingConfig()

    def slots(section):
        configs = mixture_configs(base, section["mixture"])
        return section["n_envs"] * sum(c.n_pursuers for c in configs)

    assert slots(derived) == slots(recipe)
    assert derived["mixture"]["n_pursuers"] == [3] and "prey_mode" not in derived["mixture"]
    assert derived["tolerance_curriculum"]["until"] == 3_000_000
