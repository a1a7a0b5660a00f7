"""Episodes to GIF or MP4 files (imageio), from the environment's ``rgb_array`` renderer.

Frames carry the renderer's overlay (time, formation error, capture state) and are identical for
identical seeds. Needs the ``render`` extra (pygame-ce, imageio, imageio-ffmpeg for MP4).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from hunting_env.baselines.memory import start_episodes
from hunting_env.config import HuntingConfig
from hunting_env.envs.parallel_env import HuntingParallelEnv
from hunting_env.observe.observation import fit_policy

VIDEO_SUFFIXES = (".gif", ".mp4")


def episode_frames(
    config: HuntingConfig,
    policy: Callable[[np.ndarray], np.ndarray],
    seed: int = 0,
    every: int = 1,
    size: int = 600,
) -> Iterator[np.ndarray]:
    """Frames of one episode: the first state, then every ``every``-th step and the last.

    ``policy`` maps the pursuers' observations ``(n, d)`` to actions ``(n, 2)``; one with
    ``observation_settings`` (a learned policy) sees the observation it was trained on, its
    fields selected by name (``observation.fit_policy``).
    """
    config, policy = fit_policy(policy, config)
    env = HuntingParallelEnv(config=config, render_mode="rgb_array", render_size=size)
    obs, _ = env.reset(seed=seed)
    start_episodes(policy, np.ones(1, dtype=bool))  # a policy with memory forgets
    yield env.render()
    step = 0
    while env.agents:
        actions = policy(np.stack([obs[a] for a in env.agents]))
        obs, *_ = env.step({a: actions[i] for i, a in enumerate(env.agents)})
        step += 1
        if step % every == 0 or not env.agents:
            yield env.render()
    env.close()


def write_video(frames: Iterator[np.ndarray] | list[np.ndarray], path: str | Path, fps: int) -> int:
    """Write ``frames`` to ``path`` (``.gif`` or ``.mp4``); returns the number of frames."""
    path = Path(path)
    if path.suffix.lower() not in VIDEO_SUFFIXES:
        raise ValueError(f"video file {path} must end in one of {list(VIDEO_SUFFIXES)}")
    try:
        import imageio.v2 as imageio
    except ImportError as exc:
        raise ImportError("videos need imageio: pip install 'hunting-env[render]'") from exc
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.stem + ".partial" + path.suffix)
    count = 0
    if path.suffix.lower() == ".gif":
        options = {"duration": 1000.0 / fps, "loop": 0}
    else:
        options = {"fps": fps, "macro_block_size": 8}
    with imageio.get_writer(partial, **options) as writer:
        for frame in frames:
            writer.append_data(frame)
            count += 1
    partial.replace(path)  # a finished file or none: never a half-written video
    return count
