"""Rendering: frames of the right shape that change with the scene; deterministic."""

import numpy as np

import hunting_env


def frames(seed, steps=5):
    env = hunting_env.parallel_env(render_mode="rgb_array")
    env.reset(seed=seed)
    out = [env.render()]
    for _ in range(steps):
        env.step({a: np.array([1.0, 0.3]) for a in env.agents})
        out.append(env.render())
    env.close()
    return out


def test_rgb_frames_have_shape_and_content():
    first = frames(0)
    for frame in first:
        assert frame.shape == (600, 600, 3) and frame.dtype == np.uint8
    # the prey (red) is drawn at the centre: the camera follows it
    centre = first[-1][295:306, 295:306].reshape(-1, 3)
    assert any(p[0] > 180 and p[1] < 80 for p in centre)
    # pursuers' colours (blue-ish) are present
    assert (np.abs(first[0].astype(int) - [31, 119, 180]).sum(axis=-1) < 10).any()
    assert not np.array_equal(first[0], first[-1])


def test_same_seed_same_frames():
    a, b = frames(3), frames(3)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))


def test_human_mode_returns_none_headless():
    env = hunting_env.parallel_env(render_mode="human")
    env.reset(seed=0)
    assert env.render() is None
    env.close()


def test_gym_view_renders():
    env = hunting_env.CentralizedHuntingEnv(render_mode="rgb_array")
    env.reset(seed=0)
    assert env.render().shape == (600, 600, 3)
