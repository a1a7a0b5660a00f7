"""Sensing delay and dropout drawn per episode (``sensing_delay_max``, ``sensing_dropout_max``):
each episode senses exactly as a task with its own drawn delay and dropout would."""

import numpy as np
import pytest

from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.observe.sensing import episode_sensing

RANGES = {"sensing_delay": 0, "sensing_delay_max": 3, "sensing_dropout_max": 0.5}


def _rollout(cfg, seed, steps=25, backend="auto"):
    sim = BatchedHunting(cfg, num_envs=1, seed=[seed], backend=backend)
    frames = [sim.reset()[0].copy()]
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        frames.append(sim.step(rng.uniform(-1, 1, (1, cfg.n_pursuers, 2))).obs[0].copy())
    return sim, np.array(frames)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_an_episode_senses_as_the_task_with_its_own_draws(backend):
    cfg = HuntingConfig(prey_mode="reactive", max_cycles=100, **RANGES)
    for seed in range(6):
        sim, frames = _rollout(cfg, seed, backend=backend)
        delay, dropout = (v[0] for v in episode_sensing(cfg, sim.state.noise_key))
        fixed = HuntingConfig(
            prey_mode="reactive", max_cycles=100, sensing_delay=int(delay),
            sensing_dropout=float(dropout),
        )  # fmt: skip
        assert np.array_equal(frames, _rollout(fixed, seed, backend=backend)[1]), seed


def test_the_draws_cover_the_ranges_and_follow_the_episode():
    cfg = HuntingConfig(**RANGES)
    sim = BatchedHunting(cfg, num_envs=400, seed=0)
    sim.reset()
    delays, dropouts = episode_sensing(cfg, sim.state.noise_key)
    counts = np.bincount(delays, minlength=4)
    assert counts.sum() == 400 and counts.min() > 70  # each of 0..3 about a quarter
    assert 0.0 <= dropouts.min() < 0.05 and 0.45 < dropouts.max() <= 0.5
    # a fixed task draws nothing: its delay and dropout are the fields themselves
    fixed = HuntingConfig(sensing_delay=2, sensing_dropout=0.2)
    d, p = episode_sensing(fixed, sim.state.noise_key)
    assert (d == 2).all() and (p == 0.2).all()
    # the same episode draws the same alone and in slot 4 of 6
    alone = BatchedHunting(cfg, num_envs=1, seed=[9])
    batch = BatchedHunting(cfg, num_envs=6, seed=[1, 2, 3, 4, 9, 5])
    alone.reset(), batch.reset()
    a = episode_sensing(cfg, alone.state.noise_key)
    b = episode_sensing(cfg, batch.state.noise_key)
    assert a[0][0] == b[0][4] and a[1][0] == b[1][4]


def test_a_range_below_its_lower_end_is_refused():
    with pytest.raises(ValueError, match=r"sensing_delay_max=1 is invalid; allowed: 0 .* >= "):
        HuntingConfig(sensing_delay=2, sensing_delay_max=1)
    with pytest.raises(ValueError, match=r"sensing_dropout_max=0.1 is invalid"):
        HuntingConfig(sensing_dropout=0.2, sensing_dropout_max=0.1)
    assert HuntingConfig(sensing_delay_max=3).has_sensing
