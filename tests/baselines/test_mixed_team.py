"""Mixed teams: per-pursuer limits in the physics, the observation and the laws."""

import numpy as np
import pytest

from hunting_env import BatchedHunting, HuntingConfig, SinglePursuerHuntingEnv
from hunting_env.baselines import POLICIES
from hunting_env.baselines.decode import action_limits
from hunting_env.observe.observation import obs_fields

BACKENDS = ["numpy", "numba"]
MIXED = dict(
    n_pursuers=3, a_max=(10.0, 4.0, 7.0), omega_max=(3.0, 1.0, 2.0), v_max=(20.0, 8.0, 14.0)
)


@pytest.mark.parametrize("backend", BACKENDS)
def test_each_pursuer_keeps_its_own_limits(backend):
    cfg = HuntingConfig(**MIXED, v_min=-3.0)
    sim = BatchedHunting(cfg, num_envs=20, seed=1, backend=backend)
    sim.reset()
    rng = np.random.default_rng(0)
    top = np.zeros(3)
    for t in range(80):
        actions = rng.choice([-1.0, 1.0], (20, 3, 2))
        actions[..., 0] = 1.0 if t < 30 else actions[..., 0]  # flat out first, then at random
        sim.step(actions)
        controls, speeds = sim.state.controls[:, :3], sim.state.pursuers[..., 3]
        assert (np.abs(controls[..., 0]) <= np.array(MIXED["a_max"]) + 1e-9).all()
        assert (np.abs(controls[..., 1]) <= np.array(MIXED["omega_max"]) + 1e-9).all()
        assert (speeds <= np.array(MIXED["v_max"]) + 1e-9).all() and (speeds >= -3 - 1e-9).all()
        top = np.maximum(top, speeds.max(axis=0))
    assert np.allclose(top, MIXED["v_max"])  # each reached its own top speed, no more


def test_the_limits_are_observed_and_the_laws_saturate_at_them():
    cfg = HuntingConfig(**MIXED)
    names = obs_fields(cfg)
    assert names[-3:] == ("A_MAX", "OMEGA_MAX", "V_MAX")
    obs = BatchedHunting(cfg, num_envs=4, seed=0).reset()
    limits = np.array([MIXED[k] for k in ("a_max", "omega_max", "v_max")]).T
    assert np.allclose(obs[0, :, -3:], limits / [10, 3, 20])
    limits = action_limits(obs, cfg)
    assert np.allclose(limits[0], [[10, 3], [4, 1], [7, 2]], atol=1e-5)
    law = POLICIES["cooperative"](cfg)
    controls = law.controls(obs)
    actions = law(obs)
    assert np.allclose(actions, np.clip(controls / limits, -1, 1), atol=1e-6)
    # one pursuer's rows alone (a single-pursuer view's teammates) give the same actions
    assert np.allclose(law(obs[:, 1:]), actions[:, 1:], atol=1e-6)


def test_a_single_pursuer_view_of_a_mixed_team_runs_its_teammates():
    env = SinglePursuerHuntingEnv(config=HuntingConfig(**MIXED), learner=1)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (len(obs_fields(env.config)),)
    for _ in range(5):
        obs, reward, *_ = env.step(np.zeros(2, dtype=np.float32))
    assert np.isfinite(obs).all() and np.isfinite(reward)


@pytest.mark.parametrize(
    "changes, match",
    [
        ({"v_max": (20.0, 10.0)}, "v_max=.*has 2 values"),
        ({"a_max": (10.0, -1.0, 3.0)}, "a_max\\[1\\]"),
        ({"omega_max": (3.0, float("nan"), 1.0)}, "omega_max\\[1\\]"),
        ({"v_max": (20.0, 10.0, "x")}, "v_max\\[2\\]"),
    ],
)
def test_bad_limits_name_the_pursuer(changes, match):
    with pytest.raises(ValueError, match=match):
        HuntingConfig(**changes)
