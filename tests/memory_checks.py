"""Checks that every trained run with memory passes (the LSTM of test_recurrent.py, the GRU of
test_torchrl_memory.py): it replays its recorded actions, what it remembers matters, and an
episode gets the same actions alone and in slot 4 of 6 through auto-resets."""

import numpy as np

from hunting_env import HuntingConfig
from hunting_env.baselines.memory import start_episodes
from hunting_env.envs.vec_env import PreyVecEnv
from hunting_env.training.population.ship import record_actions, replay
from hunting_env.training.runs.policy import load_run


def replays_its_recorded_actions_and_remembers(run) -> None:
    record = record_actions(load_run(run))
    assert record["observations"].shape == (176, 3, 19)  # every step to the last recorded
    fresh = load_run(run)
    assert np.allclose(replay(fresh, record["observations"]), record["actions"], atol=1e-5)
    # what it remembers matters: forgetting halfway changes the actions that follow
    start_episodes(fresh, np.ones(1, dtype=bool))
    for seen in record["observations"][:100]:
        fresh(seen[None])
    start_episodes(fresh, np.ones(1, dtype=bool))
    forgot = np.stack([fresh(seen[None])[0] for seen in record["observations"][100:]])
    assert not np.allclose(forgot, record["actions"][100:], atol=1e-4)


def acts_alike_alone_and_in_slot_4_of_6(run) -> None:
    # the team with memory plays the pursuers of a PreyVecEnv: its actions show in the prey's
    # observations, which must be those of the same episode played alone, past its auto-reset
    cfg = HuntingConfig(n_pursuers=3, max_cycles=12, prey_mode="reactive")
    alone = PreyVecEnv(cfg, num_episodes=1, pursuers=[load_run(run)])
    batch = PreyVecEnv(cfg, num_episodes=6, pursuers=[load_run(run)])
    alone.seed(40), batch.seed(36)  # episode b is seeded 36 + b: slot 4 is seeded 40
    alone.reset(), batch.reset()
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(30):
        turns = rng.uniform(-1, 1, (6, 1))
        alone.step_async(turns[4:5]), batch.step_async(turns)
        (a, _, done_a, _), (b, _, done_b, _) = alone.step_wait(), batch.step_wait()
        assert np.allclose(a[0], b[4], atol=1e-6) and done_a[0] == done_b[4]
        ends += int(done_a[0])
    assert ends >= 2  # two auto-resets crossed
