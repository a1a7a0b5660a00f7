"""A pygame renderer: pursuers as oriented triangles, the prey, the desired circle and slots,
short trails, and time, formation error and capture state as text. The camera follows the prey
and zooms to keep every pursuer in view.

pygame (the ``pygame-ce`` distribution, which PettingZoo's MPE also uses) is imported here only,
so the core install does not need it: ``pip install "hunting-env[render]"``.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from hunting_env.config import HuntingConfig
from hunting_env.envs import palette
from hunting_env.model.dynamics import THETA

TRAIL_LENGTH = 60
"""Positions kept per body for the trails."""

BACKGROUND = (250, 250, 247)
CIRCLE = (170, 170, 170)
SLOT = (120, 120, 120)
TEXT = (30, 30, 30)
OBSTACLE = (110, 110, 120)
WALL = (60, 60, 60)


def _import_pygame():
    try:
        import pygame
    except ImportError as exc:
        raise ImportError(
            "rendering needs pygame: pip install 'hunting-env[render]' (pygame-ce)"
        ) from exc
    return pygame


def legend_names(n_pursuers: int) -> list[str]:
    """The bodies' names in the legend: the agents' own (``pursuer_0`` …), then the prey."""
    return [f"pursuer_{i}" for i in range(n_pursuers)] + ["prey"]


class Renderer:
    """Draws one episode's state; ``rgb_array`` returns frames, ``human`` shows a window."""

    def __init__(self, cfg: HuntingConfig, render_mode: str, size: int = 600) -> None:
        self.pygame = _import_pygame()
        self.cfg = cfg
        self.render_mode = render_mode
        self.size = size
        if render_mode == "human":
            self.pygame.init()
            self.window = self.pygame.display.set_mode((size, size))
            self.pygame.display.set_caption("hunting-env")
            self.clock = self.pygame.time.Clock()
        else:
            self.pygame.font.init()  # off-screen drawing needs no display (nor a video driver)
        self.canvas = self.pygame.Surface((size, size))
        self.font = self.pygame.font.Font(None, max(12, size * 22 // 600))

    def draw(
        self,
        bodies: np.ndarray,
        slots: np.ndarray,
        trails: np.ndarray,
        time: float,
        formation_error: float,
        captured: bool,
        obstacles: np.ndarray | None = None,
    ) -> np.ndarray | None:
        """Render bodies ``(n + 1, 4)``, slots ``(n,)``, trails ``(T, n + 1, 2)`` and the
        obstacles ``(K, 3)`` and walls of the arena, where there are any."""
        pg, canvas, cfg = self.pygame, self.canvas, self.cfg
        prey = bodies[-1]
        spread = np.abs(bodies[:, :2] - prey[:2]).max()
        half_width = max(2.5 * cfg.r0, 1.15 * spread)
        scale = 0.5 * self.size / half_width

        def to_screen(xy: np.ndarray) -> np.ndarray:
            rel = (np.asarray(xy) - prey[:2]) * scale
            return np.stack([self.size / 2 + rel[..., 0], self.size / 2 - rel[..., 1]], axis=-1)

        canvas.fill(BACKGROUND)
        for x, y, radius in () if obstacles is None else obstacles:
            if radius > 0.0:
                pg.draw.circle(canvas, OBSTACLE, to_screen((x, y)), max(1.0, radius * scale))
        if cfg.arena_half_width > 0.0:
            low = to_screen((-cfg.arena_half_width, cfg.arena_half_width))
            side = 2.0 * cfg.arena_half_width * scale
            pg.draw.rect(canvas, WALL, pg.Rect(*low.tolist(), side, side), width=3)
        centre = to_screen(prey[:2])
        pg.draw.circle(canvas, CIRCLE, centre, cfg.r0 * scale, width=1)
        for phi in slots:
            slot = prey[:2] - cfg.r0 * np.array([np.cos(phi), np.sin(phi)])
            pg.draw.circle(canvas, SLOT, to_screen(slot), 4, width=1)
        colours = [palette.pursuer(i) for i in range(len(bodies) - 1)]
        colours.append(palette.PREY)
        if len(trails) > 1:
            screen_trails = to_screen(trails)
            for body, colour in enumerate(colours):
                faded = tuple(int(0.45 * c + 0.55 * b) for c, b in zip(colour, BACKGROUND))
                pg.draw.lines(canvas, faded, False, screen_trails[:, body].tolist(), 2)
        for body, colour in zip(bodies, colours):
            self._triangle(canvas, to_screen(body[:2]), body[THETA], colour)
        status = "captured" if captured else "hunting"
        lines = [f"t = {time:6.1f} s", f"formation error = {formation_error:.3f}", status]
        for row, text in enumerate(lines):
            canvas.blit(self.font.render(text, True, TEXT), (10, 10 + 20 * row))
        self._legend(canvas, colours)

        if self.render_mode == "human":
            self.window.blit(canvas, (0, 0))
            pg.event.pump()
            pg.display.flip()
            self.clock.tick(max(1, round(1.0 / cfg.dt)))
            return None
        return np.transpose(pg.surfarray.array3d(canvas), (1, 0, 2)).copy()

    def _legend(self, canvas, colours) -> None:
        """The bodies' names in their colours, down the right-hand edge (the prey last)."""
        names = legend_names(len(colours) - 1)
        if len(names) > 9:  # large teams: the first pursuers, then the prey
            names, colours = names[:8] + ["..."] + names[-1:], colours[:8] + [TEXT] + colours[-1:]
        step = self.font.get_linesize()
        for row, (name, colour) in enumerate(zip(names, colours)):
            label = self.font.render(name, True, colour)
            canvas.blit(label, (self.size - label.get_width() - 10, 10 + step * row))

    def _triangle(self, canvas, centre: np.ndarray, heading: float, colour) -> None:
        # Screen y points down, so the heading is mirrored.
        forward = np.array([np.cos(heading), -np.sin(heading)])
        left = np.array([-forward[1], forward[0]])
        tip = centre + 11 * forward
        back_left = centre - 7 * forward + 6 * left
        back_right = centre - 7 * forward - 6 * left
        self.pygame.draw.polygon(
            canvas, colour, [tip.tolist(), back_left.tolist(), back_right.tolist()]
        )

    def close(self) -> None:
        """Close the window (``human``). pygame itself stays initialised: other environments
        of the process may still be drawing with its fonts (``pygame.quit`` would end theirs)."""
        if self.render_mode == "human":
            self.pygame.display.quit()
        self.font = None


__all__ = ["Renderer", "legend_names"]


class EpisodeView:
    """The trail of one episode of a ``BatchedHunting`` and a renderer made on first draw.

    Shared by the PettingZoo environment and the Gymnasium views; pickles without its
    renderer (a pygame surface), which is rebuilt when next drawn.
    """

    def __init__(self, cfg: HuntingConfig, render_mode: str | None, size: int = 600) -> None:
        if isinstance(size, bool) or not isinstance(size, int) or not 64 <= size <= 4096:
            raise ValueError(f"render size={size!r} is invalid; allowed: an integer in [64, 4096]")
        self.cfg = cfg
        self.render_mode = render_mode
        self.size = size
        self.trails: deque[np.ndarray] = deque(maxlen=TRAIL_LENGTH)
        self.renderer: Renderer | None = None

    def record(self, sim, episode: int = 0, restart: bool = False) -> None:
        """Append the bodies' positions of the batch's ``episode`` (``restart``: after
        clearing the trail)."""
        if self.render_mode is None:
            return
        if restart:
            self.trails.clear()
        self.trails.append(sim.state.bodies[episode, :, :2].copy())

    def draw(self, sim, episode: int = 0) -> np.ndarray | None:
        """Draw the batch's ``episode`` in its current state, with its trail."""
        if sim.state is None:
            raise RuntimeError("render() called before reset()")
        if self.renderer is None:
            self.renderer = Renderer(self.cfg, self.render_mode, self.size)
        info = sim.infos()
        return self.renderer.draw(
            bodies=sim.state.bodies[episode],
            slots=sim.state.slots[episode],
            trails=np.stack(self.trails),
            time=float(info["time"][episode]),
            formation_error=float(info["formation_error"][episode]),
            captured=bool(info["captured"][episode]),
            obstacles=sim.state.obstacles[episode],
        )

    def close(self) -> None:
        """Close the renderer, if one was made."""
        if self.renderer is not None:
            self.renderer.close()
            self.renderer = None

    def __getstate__(self) -> dict:
        return {**self.__dict__, "renderer": None}
