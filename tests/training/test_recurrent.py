"""Teams with memory: RecurrentPPO trained from the command line with its recipe, and played
with its LSTM state kept per episode and forgotten at every episode start."""

import json

import numpy as np
import pytest

pytest.importorskip("sb3_contrib")

from memory_checks import (  # noqa: E402
    acts_alike_alone_and_in_slot_4_of_6,
    replays_its_recorded_actions_and_remembers,
)

from hunting_env import BatchedHunting, HuntingConfig  # noqa: E402
from hunting_env.baselines.memory import has_memory, start_episodes  # noqa: E402
from hunting_env.baselines.registry import per_config  # noqa: E402
from hunting_env.cli import main as cli  # noqa: E402
from hunting_env.training.runs.policy import load_run  # noqa: E402

pytestmark = pytest.mark.slow  # end to end: trains or runs a command (docs/architecture.md)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    # the recipe as it ships, for one rollout (its smallest whole number of agent-steps)
    out = tmp_path_factory.mktemp("recurrent")
    argv = ["train", "--algo", "recurrent_ppo", "--scenario", "reactive", "--timesteps", "2000"]
    cli([*argv, "--eval-freq", "0", "--out", str(out), "--no-progress-bar"])
    return out / "reactive" / "recurrent_ppo_s0"


def test_the_recipe_trains_from_the_command_line(run):
    record = json.loads((run / "run.json").read_text())
    assert record["args"]["algo"] == "recurrent_ppo" and record["timesteps"] > 0
    assert record["train_configs"] == 3 * 2 * 2 * 2 * 2  # sizes, preys, speeds, delay, dropout
    policy = load_run(run)
    assert policy.recurrent and has_memory(policy)
    # evaluated and rendered from the command line like any run
    out = run.parent / "eval"
    argv = ["evaluate", "--policy", "cooperative", "--learned", f"lstm={run}", "--scenario"]
    cli([*argv, "delayed", "--episodes", "2", "--out", str(out)])
    assert "| delayed | lstm |" in (out / "results.md").read_text()
    cli(["render", "--checkpoint", str(run), "--scenario", "delayed", "--every", "100",
         "--out", str(run.parent / "lstm.gif")])  # fmt: skip
    assert (run.parent / "lstm.gif").stat().st_size > 0


def test_a_recurrent_run_replays_its_recorded_actions_and_remembers(run):
    replays_its_recorded_actions_and_remembers(run)


def test_an_episode_gets_the_same_actions_alone_and_in_slot_4_of_6_through_an_auto_reset(run):
    acts_alike_alone_and_in_slot_4_of_6(run)


def test_one_policy_with_memory_is_refused_for_several_configurations(run):
    configs = [HuntingConfig(n_pursuers=3), HuntingConfig(n_pursuers=4)]
    policy = load_run(run)
    with pytest.raises(ValueError, match="policy with memory .* one batch of episodes"):
        per_config(policy, configs, lambda spec, c: spec)
    # a policy without memory is shared as before, and a batch of another shape starts anew
    assert len(per_config("cooperative", configs, lambda spec, c: spec)) == 2
    sim = BatchedHunting(configs[0].replace(obs_version=1), num_envs=2, seed=0)
    first = policy(sim.reset())
    assert np.allclose(
        policy(np.concatenate([sim.observations()] * 2)), np.concatenate([first] * 2)
    )


def test_a_pool_tells_each_member_with_memory_of_its_own_episodes():
    from hunting_env.baselines.registry import Pool

    class Remembers:
        def __init__(self):
            self.started = []

        def __call__(self, obs):
            return np.zeros(obs.shape[:-1] + (2,))

        def episodes_started(self, starts):
            self.started.append(starts.tolist())

    first, second = Remembers(), Remembers()
    pool = Pool([first, lambda obs: np.zeros(obs.shape[:-1] + (2,)), second])
    start_episodes(pool, np.array([True, False, False, True, True, False, False]))
    assert first.started == [[True, True, False]] and second.started == [[False, False]]
    assert not has_memory(Pool([lambda obs: obs]))  # a pool without memory needs no calls
