"""The compiled step agrees with the numpy reference over random states and configurations."""

from pathlib import Path

import numpy as np
import pytest

import hunting_env
from hunting_env import BatchedHunting, HuntingConfig
from hunting_env.core import compiled_step as kernels
from hunting_env.core.batched import BACKENDS

CONFIGS = [
    HuntingConfig(),
    HuntingConfig(n_pursuers=2, prey_mode="straight", slot_assignment="fixed", dt=0.05),
    HuntingConfig(
        n_pursuers=6, prey_mode="reactive_noisy", substeps=3, v_min=-5.0, reward_sharing="team"
    ),
    HuntingConfig(n_pursuers=5, prey_mode="random", prey_speed=14.0, a_max=4.0, omega_max=1.0),
    HuntingConfig(
        n_pursuers=8,
        prey_mode="mixed",
        capture_tol_r=3.0,
        capture_tol_beta=0.5,
        capture_hold_time=0.0,
        obs_distance_clip=5.0,
    ),
]


@pytest.mark.parametrize("cfg", CONFIGS, ids=lambda c: f"n{c.n_pursuers}-{c.prey_mode}")
def test_compiled_and_reference_paths_agree(cfg):
    assert kernels.AVAILABLE  # the dev install has numba; the numpy path is the fallback
    fast = BatchedHunting(cfg, num_envs=32, seed=9, backend="numba")
    reference = BatchedHunting(cfg, num_envs=32, seed=9, backend="numpy")
    assert np.array_equal(fast.reset(), reference.reset())
    rng = np.random.default_rng(2)
    for _ in range(60):
        actions = rng.uniform(-1.5, 1.5, (32, cfg.n_pursuers, 2))
        a, b = fast.step(actions), reference.step(actions)
        assert np.allclose(fast.state.bodies, reference.state.bodies, rtol=1e-9, atol=1e-9)
        assert np.allclose(fast.state.controls, reference.state.controls, rtol=1e-9, atol=1e-9)
        assert np.allclose(a.obs, b.obs, atol=1e-6)
        assert np.allclose(a.rewards, b.rewards, rtol=1e-9, atol=1e-9)
        assert np.array_equal(a.terminated, b.terminated) and np.array_equal(
            a.truncated, b.truncated
        )
        for key in a.infos:
            assert np.allclose(a.infos[key], b.infos[key], rtol=1e-9, atol=1e-9), key


def test_compiled_path_on_far_and_coincident_pursuers():
    cfg = HuntingConfig(
        start="fixed",
        initial_pursuers=((0.0, 0.0, 0.0, 0.0), (4e4, -3e4, 1.0, 0.0), (1e-9, 0.0, 2.0, 0.0)),
        initial_prey=(0.0, 0.0, 0.5),
    )
    fast = BatchedHunting(cfg, num_envs=1, seed=0, backend="numba")
    reference = BatchedHunting(cfg, num_envs=1, seed=0, backend="numpy")
    fast.reset(), reference.reset()
    for _ in range(20):
        a, b = fast.step(np.ones((1, 3, 2))), reference.step(np.ones((1, 3, 2)))
        assert np.isfinite(a.obs).all() and np.isfinite(a.rewards).all()
        assert np.allclose(a.obs, b.obs, atol=1e-5)


def test_backend_choice():
    assert BACKENDS == ("auto", "numpy", "numba")
    assert BatchedHunting(HuntingConfig()).backend == "numba"
    with pytest.raises(ValueError, match="backend='cuda'"):
        BatchedHunting(HuntingConfig(), backend="cuda")


def test_every_entry_point_takes_the_backend():
    import hunting_env
    from hunting_env.envs.vec_env import HuntingVecEnv

    assert hunting_env.parallel_env(backend="numpy").sim.backend == "numpy"
    assert hunting_env.CentralizedHuntingEnv(backend="numpy").sim.backend == "numpy"
    assert HuntingVecEnv(num_episodes=2, backend="numba").sim.backend == "numba"
    with pytest.raises(ValueError, match="backend='gpu'"):
        hunting_env.parallel_env(backend="gpu")


@pytest.mark.parametrize("terminate_on_capture", [True, False])
def test_both_paths_end_episodes_and_report_them_alike(terminate_on_capture):
    cfg = HuntingConfig(
        n_pursuers=3,
        max_cycles=25,
        capture_tol_r=40.0,
        capture_tol_beta=3.0,
        capture_hold_time=0.5,
        terminate_on_capture=terminate_on_capture,
    )
    runs = [
        BatchedHunting(cfg, num_envs=16, seed=4, backend=backend, autoreset=True)
        for backend in ("numba", "numpy")
    ]
    for sim in runs:
        sim.reset()
    rng = np.random.default_rng(5)
    ended = captured = 0
    for _ in range(80):
        actions = rng.uniform(-1, 1, (16, 3, 2))
        a, b = (sim.step(actions) for sim in runs)
        assert np.array_equal(a.terminated, b.terminated)
        assert np.array_equal(a.truncated, b.truncated)
        for infos, other in ((a.infos, b.infos), (a.final_infos, b.final_infos)):
            assert (infos is None) == (other is None)
            for key in infos or ():
                assert np.allclose(infos[key], other[key], rtol=1e-9, atol=1e-9), key
        ended += int((a.terminated | a.truncated).sum())
        captured += int(a.infos["captured"].sum() + a.terminated.sum())
    assert ended > 16 and captured > 0  # both ways of ending and capture were exercised


def test_the_cache_follows_every_module_of_the_package(tmp_path, monkeypatch):
    from hunting_env.model import compiled

    # the compiled step and the scalar forms it calls are cached in the package's folder ...
    for function in (kernels.step_kernel, hunting_env.model.reward.reward_one):
        assert function._cache._cache_path.startswith(str(compiled.cache_dir()))
    # ... whose name changes with any module's source, in any layer, not only with the
    # kernel's own file
    assert compiled.PACKAGE_DIR == Path(hunting_env.__file__).resolve().parent
    for source in compiled.PACKAGE_DIR.rglob("*.py"):
        copy = tmp_path / source.relative_to(compiled.PACKAGE_DIR)
        copy.parent.mkdir(parents=True, exist_ok=True)
        copy.write_bytes(source.read_bytes())
    monkeypatch.setattr(compiled, "PACKAGE_DIR", tmp_path)
    for edited in ("model/reward.py", "observe/observation.py", "core/compiled_step.py"):
        before = compiled.package_fingerprint()
        module = tmp_path / edited
        module.write_text(module.read_text() + "\n# a new term\n")
        assert compiled.package_fingerprint() != before, edited
