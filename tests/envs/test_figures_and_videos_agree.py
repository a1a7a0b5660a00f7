"""The figures and the videos speak one visual language: the same colour for the same body, a
legend in both, and a view in which the ring around the prey can be seen."""

import numpy as np
from matplotlib.colors import to_rgb

import hunting_env
from hunting_env import HuntingConfig
from hunting_env.baselines import CooperativeLyapunovPolicy
from hunting_env.envs import palette
from hunting_env.paper import figures as paper_figures
from hunting_env.paper.episodes import record_episode


def test_trajectory_figure_shows_the_plane_and_the_prey_frame_in_the_video_colours():
    cfg = HuntingConfig.paper_case_a(max_cycles=300)
    record = record_episode(cfg, CooperativeLyapunovPolicy(cfg))
    fig = paper_figures.trajectory_figure(record, cfg.r0, "case A")
    world, relative = fig.axes
    for axes in (world, relative):
        colours = {tuple(np.round(to_rgb(line.get_color()), 3)) for line in axes.get_lines()}
        for i in range(cfg.n_pursuers):
            assert tuple(np.round(palette.to_matplotlib(palette.pursuer(i)), 3)) in colours
        assert tuple(np.round(palette.to_matplotlib(palette.PREY), 3)) in colours
    # the prey frame is a few radii across, where the plane spans hundreds of metres
    assert relative.get_xlim() == (-3 * cfg.r0, 3 * cfg.r0)
    assert np.ptp(world.get_xlim()) > 10 * np.ptp(relative.get_xlim()) / 6
    circle = [line for line in relative.get_lines() if line.get_label() == "r = r0"][0]
    assert np.allclose(np.hypot(*circle.get_data()), cfg.r0)
    assert "prey" in [t.get_text() for t in world.get_legend().get_texts()]


def test_video_frames_carry_a_legend_in_the_figures_colours():
    env = hunting_env.parallel_env(n_pursuers=3, render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    env.close()
    right_band = frame[:120, -110:].reshape(-1, 3)  # the legend, top right
    for rgb in [palette.pursuer(i) for i in range(3)] + [palette.PREY]:
        assert (np.abs(right_band.astype(int) - rgb).sum(axis=1) < 30).sum() > 5, rgb
